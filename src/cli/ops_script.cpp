#include "cli/ops_script.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <span>

#include "cli/ops_script_words.h"
#include "cli/select_tools.h"
#include "selection/combine.h"

namespace pcan::cli {

namespace {

std::string joined(const std::vector<std::string>& w, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < w.size(); ++i) s += (i > from ? " " : "") + w[i];
  return s;
}

bool isAllDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

constexpr std::uint64_t kMaxHistorySteps = 1000000;  // more than any history holds: undo stops where it ends

class Interpreter {
 public:
  Interpreter(document::Document& d, bool quiet) : m_doc(d), m_quiet(quiet) {}

  // One line's words; an error message (no position) when it fails.
  core::Status run(const std::vector<ScriptWord>& line) {
    m_line = &line;
    std::vector<std::string> w;
    for (const ScriptWord& word : line) w.push_back(word.text);
    const std::string& op = w[0];
    if (op == "create") return create(w);
    if (op == "delete") return deleteGroups();
    if (op == "clear") return clear();
    if (op == "rename") return rename(w);
    if (op == "label" || op == "unlabel") return label(w);
    if (op == "recolour" || op == "recolor") return recolour(w);
    if (op == "lock" || op == "unlock") return flag(&annotation::Annotation::setLocked, op == "lock", op + "ed");
    if (op == "select-group" || op == "deselect-group") {
      return flag(&annotation::Annotation::setSelected, op == "select-group",
                  op == "select-group" ? "selected in the group list:" : "deselected in the group list:");
    }
    if (op == "show" || op == "hide")
      return flag(&annotation::Annotation::setVisible, op == "show", op == "show" ? "showed" : "hid");
    if (op == "primitive") return primitive(w);
    if (op == "select") return select(w);
    if (op == "clear-selection") {
      m_doc.clearSelection();
      return say("temporary selection cleared");
    }
    if (op == "add" || op == "remove") return move(w);
    if (op == "union") return unite();
    if (op == "undo" || op == "redo") return history(w);
    if (op == "export") return exportAs(w);
    if (op == "save") {
      if (w.size() != 1) return wrong("save takes nothing (save-as FILE.pcf names a new packet)");
      if (auto s = m_doc.save(); !s) return s;
      return say("saved " + m_doc.packet()->glf + " and " + m_doc.packet()->slf);
    }
    if (op == "save-as") {
      if (w.size() != 2) return wrong("save-as FILE.pcf");
      if (auto s = m_doc.saveAs(w[1]); !s) return s;
      return say("saved the packet " + m_doc.packet()->pcf + " with " + m_doc.packet()->glf + " and " +
                 m_doc.packet()->slf);
    }
    return wrong("unknown operation " + op +
                 "; known: create delete clear rename label unlabel recolour lock unlock select-group "
                 "deselect-group show hide primitive select clear-selection add remove union undo redo export save "
                 "save-as");
  }

 private:
  annotation::Annotation& model() { return m_doc.annotation(); }

  core::Status say(const std::string& what) {
    if (!m_quiet) std::printf("%s\n", what.c_str());
    return {};
  }
  static core::Error wrong(const std::string& message) {
    return core::makeError(core::ErrorCode::InvalidArgument, message);
  }

  // ---------------------------------------------------------------- group names

  // "group 3 (chair)", "groups 1 (floor), 2 (wall)", "no groups"; at most ten listed.
  std::string describe(std::span<const std::uint32_t> ids) {
    if (ids.empty()) return "no groups";
    std::string s = ids.size() == 1 ? "group " : "groups ";
    for (std::size_t i = 0; i < ids.size() && i < 10; ++i) {
      const annotation::Group* g = model().group(ids[i]);
      s += (i > 0 ? ", " : "") + std::to_string(ids[i]) + (g ? " (" + g->attributes.name + ")" : "");
    }
    if (ids.size() > 10) s += " and " + std::to_string(ids.size() - 10) + " more";
    return s;
  }
  std::string describe(std::uint32_t id) { return describe(std::span<const std::uint32_t>(&id, 1)); }

  // Names are unique in a script's hands, so that a name always means one group.
  core::Status checkNameFree(const std::string& name, std::span<const std::uint32_t> except = {}) {
    if (name.empty()) return wrong("a group's name cannot be empty");
    for (const auto& [id, g] : model().groups()) {
      if (g.attributes.name == name && std::find(except.begin(), except.end(), id) == except.end()) {
        return wrong("the name " + name + " is taken by group " + std::to_string(id));
      }
    }
    return {};
  }
  // The name the model gives a group created without one (annotation.h: "Group_<id>").
  std::string defaultName() { return "Group_" + std::to_string(model().nextGroupId()); }

  // One group word: a quoted word is a name; a bare one is ".", "all", "selected", an id (digits) or a name.
  core::Status resolve(const ScriptWord& word, std::vector<std::uint32_t>& ids) {
    const std::string& name = word.text;
    if (!word.quoted && (name == "all" || name == "selected")) {
      for (const auto& [id, g] : model().groups()) {
        if (name == "all" || g.attributes.selected) ids.push_back(id);
      }
      return {};
    }
    if (!word.quoted && name == ".") {
      if (!m_current) return wrong("'.' names no group yet");
      ids.push_back(*m_current);
      return {};
    }
    std::vector<std::uint32_t> named;
    for (const auto& [id, g] : model().groups()) {
      if (g.attributes.name == name) named.push_back(id);
    }
    if (!word.quoted && isAllDigits(name)) return resolveId(name, named, ids);
    if (named.empty()) return wrong("no group named " + name);
    if (named.size() > 1) {
      return wrong(std::to_string(named.size()) + " groups are named " + name + " (" + describe(named) +
                   "); name one by its id");
    }
    ids.push_back(named[0]);
    return {};
  }
  // A bare number is an id; a missing id that is some group's name gets a hint how to name it.
  core::Status resolveId(const std::string& digits, const std::vector<std::uint32_t>& named,
                         std::vector<std::uint32_t>& ids) {
    std::uint32_t id = 0;
    const bool fits = std::from_chars(digits.data(), digits.data() + digits.size(), id).ec == std::errc();
    if ((!fits || model().group(id) == nullptr) && !named.empty()) {
      return wrong("no group " + digits + "; " + describe(named) + " is named " + digits + ": write \"" + digits +
                   "\" in quotes to mean a name");
    }
    if (!fits) return wrong("no group " + digits);  // more than any id
    ids.push_back(id);  // a missing one is refused by the operation, with the model's message
    return {};
  }

  // The groups words[from...] name (see resolve). `single` > 0: only the first `single` words name
  // groups (the rest is a name or a label). None given: the current group.
  core::Result<std::vector<std::uint32_t>> groups(std::size_t from, std::size_t single = 0) {
    const std::vector<ScriptWord>& w = *m_line;
    std::vector<std::uint32_t> ids;
    const std::size_t end = single > 0 ? std::min(w.size(), from + single) : w.size();
    if (from >= end) {
      if (!m_current) return wrong(w[0].text + ": which group? (none created yet)");
      ids.push_back(*m_current);
    }
    for (std::size_t i = from; i < end; ++i) {
      if (auto s = resolve(w[i], ids); !s) return s.error();
    }
    if (ids.size() == 1) m_current = ids[0];
    return ids;
  }
  template <typename Body>
  static core::Status each(std::span<const std::uint32_t> ids, Body&& body) {
    for (std::uint32_t id : ids) {
      if (auto s = body(id); !s) return s;
    }
    return {};
  }

  // ---------------------------------------------------------------- operations

  core::Status create(const std::vector<std::string>& w) {
    annotation::GroupAttributes attributes;
    attributes.name = w.size() > 1 ? joined(w, 1) : defaultName();
    attributes.colour = annotation::defaultColour(model().nextGroupId());
    if (auto s = checkNameFree(attributes.name); !s) return wrong("create: " + s.error().message);
    auto id = model().createGroup(std::move(attributes));
    if (!id) return id.error();
    m_current = id.value();
    return say("created " + describe(id.value()));
  }
  core::Status deleteGroups() {
    auto ids = groups(1);
    if (!ids) return ids.error();
    const std::string what = describe(ids.value());
    if (auto s = model().deleteGroups(ids.value()); !s) return s;
    return say("deleted " + what);
  }
  core::Status clear() {
    auto kept = model().clearAll();
    if (!kept) return kept.error();
    return say("cleared; " + std::to_string(kept.value()) + " locked groups kept");
  }
  core::Status rename(const std::vector<std::string>& w) {
    if (w.size() < 3) return wrong("rename GROUP NAME");
    auto ids = groups(1, 1);
    if (!ids) return ids.error();
    if (ids.value().size() != 1) return wrong("rename takes one group, not " + describe(ids.value()));
    const std::string name = joined(w, 2), before = describe(ids.value());
    if (auto s = checkNameFree(name, ids.value()); !s) return wrong("rename: " + s.error().message);
    if (auto s = model().rename(ids.value()[0], name); !s) return s;
    return say("renamed " + before + " to " + name);
  }
  core::Status label(const std::vector<std::string>& w) {
    const bool isLabel = w[0] == "label";
    if (isLabel && w.size() < 3) return wrong("label GROUP LABEL");
    auto ids = groups(1, 1);
    if (!ids) return ids.error();
    const std::string text = isLabel ? joined(w, 2) : "";
    if (auto s = model().setLabel(ids.value(), text); !s) return s;
    return say(isLabel ? "labelled " + describe(ids.value()) + " as " + text : "unlabelled " + describe(ids.value()));
  }
  core::Status recolour(const std::vector<std::string>& w) {
    if (w.size() != 3) return wrong("recolour GROUP R,G,B (0 to 255)");
    const auto colour = parseColour(w[2]);
    if (!colour) return colour.error();
    auto ids = groups(1, 1);
    if (!ids) return ids.error();
    if (auto s = model().setColour(ids.value(), colour.value()); !s) return s;
    return say("recoloured " + describe(ids.value()) + " to " + w[2]);
  }
  // lock/unlock, select-group/deselect-group, show/hide: one flag of the groups named.
  core::Status flag(core::Status (annotation::Annotation::*set)(std::span<const std::uint32_t>, bool), bool on,
                    const std::string& verb) {
    auto ids = groups(1);
    if (!ids) return ids.error();
    if (auto s = (model().*set)(ids.value(), on); !s) return s;
    return say(verb + " " + describe(ids.value()));
  }
  core::Status primitive(const std::vector<std::string>& w) {
    const bool none = w.size() == 3 && w[2] == "none";
    if (w.size() != 4 && !none) {
      return wrong(
          "primitive GROUP none | primitive GROUP TYPE P1,P2,... (plane, sphere, cylinder, cone, torus; "
          "docs/formats.md, GLF)");
    }
    std::optional<core::Primitive> p;
    if (!none) {
      auto parsed = parsePrimitive(w[2], w[3]);
      if (!parsed) return parsed.error();
      p = parsed.value();
    }
    auto ids = groups(1, 1);
    if (!ids) return ids.error();
    if (auto s = each(ids.value(), [&](auto id) { return model().setPrimitive(id, p); }); !s) return s;
    if (!p) return say("removed the primitive of " + describe(ids.value()));
    return say("gave " + describe(ids.value()) + " the " + w[2] + " " + formatParameters(*p));
  }
  // add GROUP | add new [LABEL] | remove GROUP | remove all: the temporary selection into a group,
  // into a new one, out of one, out of every group it touches.
  core::Status move(const std::vector<std::string>& w) {
    const std::vector<ScriptWord>& words = *m_line;
    if (w[0] == "add" && words.size() >= 2 && !words[1].quoted && w[1] == "new") {
      std::size_t refused = 0;
      auto id = m_doc.addSelectionToNewGroup({}, joined(w, 2), &refused);
      if (!id) return id.error();
      m_current = id.value();
      return say("added " + std::to_string(model().group(id.value())->pointCount) + " points to a new " +
                 describe(id.value()) + (w.size() > 2 ? ", labelled " + joined(w, 2) : "") + "; " +
                 std::to_string(refused) + " refused (locked)");
    }
    if (w[0] == "remove" && words.size() == 2 && !words[1].quoted && w[1] == "all") {
      std::size_t refused = 0;
      auto n = m_doc.removeSelectionFromGroups(&refused);
      if (!n) return n.error();
      return say("removed " + std::to_string(n.value()) + " from their groups; " + std::to_string(refused) +
                 " refused (locked)");
    }
    auto ids = groups(1);
    if (!ids) return ids.error();
    if (ids.value().size() != 1) return wrong(w[0] + " takes one group");
    const std::uint32_t id = ids.value()[0];
    if (w[0] == "add") {
      auto r = m_doc.addSelectionTo(id);
      if (!r) return r.error();
      return say("added " + std::to_string(r.value().added) + " points and " + std::to_string(r.value().pixelsAdded) +
                 " invalid pixels to group " + std::to_string(id) + "; " + std::to_string(r.value().refusedLocked) +
                 " refused (locked), " + std::to_string(r.value().alreadyInGroup) + " already in it");
    }
    auto r = model().remove(id, m_doc.selection().points, m_doc.selection().pixels);
    if (!r) return r.error();
    return say("removed " + std::to_string(r.value()) + " from group " + std::to_string(id));
  }
  core::Status unite() {
    auto ids = groups(1);
    if (!ids) return ids.error();
    const std::string sources = describe(ids.value());
    if (auto s = checkNameFree(defaultName(), ids.value()); !s) return wrong("union: " + s.error().message);
    auto u = model().unite(ids.value());
    if (!u) return u.error();
    m_current = u.value();
    const std::string& label = model().group(u.value())->attributes.label;
    return say("united " + sources + " into " + describe(u.value()) +
               (label.empty() ? ", unlabelled" : ", labelled " + label));
  }
  // undo/redo [N]: as many steps as there are, up to N; fewer is not an error but is said.
  core::Status history(const std::vector<std::string>& w) {
    const bool isUndo = w[0] == "undo";
    if (w.size() > 2) return wrong(w[0] + " [N]");
    std::uint64_t asked = 1;
    if (w.size() == 2) {
      auto n = parseCount(w[1], 1, kMaxHistorySteps, w[0] + " N");
      if (!n) return n.error();
      asked = n.value();
    }
    std::string steps;
    std::uint64_t done = 0;
    for (; done < asked && (isUndo ? model().canUndo() : model().canRedo()); ++done) {
      const std::string before = isUndo ? model().undoSteps().back().description : "";
      if (auto s = isUndo ? model().undo() : model().redo(); !s) return s;
      steps += (done > 0 ? "; " : "") + (isUndo ? before : model().undoSteps().back().description);
    }
    const std::string verb = isUndo ? "undid" : "redid";
    if (done == 0) return say(std::string("nothing to ") + w[0]);
    const std::string count = std::to_string(done) + (done == 1 ? " step" : " steps");
    if (done < asked)
      return say(verb + " " + count + " of the " + std::to_string(asked) + " asked (nothing more to " + w[0] +
                 "): " + steps);
    return say(verb + " " + count + ": " + steps);
  }
  core::Status exportAs(const std::vector<std::string>& w) {
    annotation::ExportOptions options;
    std::vector<std::string> files;
    for (std::size_t i = 1; i < w.size(); ++i) {
      if (w[i] == "--keep-instances") {
        options.keepInstances = true;
      } else if (w[i] == "--empty-groups") {
        options.recordEmptyGroups = true;
      } else {
        files.push_back(w[i]);
      }
    }
    if (files.size() != 2) return wrong("export FORMAT PATH [--keep-instances] [--empty-groups]");
    if (auto s = m_doc.exportAs(files[0], files[1], options); !s) return s;
    return say("exported " + files[0] + " to " + files[1]);
  }
  // select [add|subtract|intersect] TOOL OPTIONS...: the select command's tools and options.
  core::Status select(const std::vector<std::string>& w) {
    std::size_t at = 1;
    selection::CombineMode mode = selection::CombineMode::Replace;
    if (w.size() > 1 && (w[1] == "add" || w[1] == "subtract" || w[1] == "intersect")) {
      mode = w[1] == "add"        ? selection::CombineMode::Add
             : w[1] == "subtract" ? selection::CombineMode::Subtract
                                  : selection::CombineMode::Intersect;
      at = 2;
    }
    if (at >= w.size())
      return wrong("select [add|subtract|intersect] TOOL OPTIONS... (the tools of pcannotate select)");
    auto options = std::make_shared<SelectOptions>();
    std::string tool;
    CLI::App app{"select"};
    app.require_subcommand(1);
    addSelectTools(app, options, false, [&](const std::string& chosen) { tool = chosen; });
    std::vector<std::string> args(w.rbegin(), w.rend() - static_cast<std::ptrdiff_t>(at));  // CLI11 wants them reversed
    try {
      app.parse(args);
    } catch (const CLI::ParseError& e) {
      return wrong("select: " + std::string(e.what()));
    }
    auto s = runTool(tool, *options, m_doc.indexes());
    if (!s) return s.error();
    document::TemporarySelection picked;
    picked.points = std::move(s.value().points);
    for (std::uint32_t p : s.value().invalidPixels) picked.pixels.push_back({static_cast<std::uint16_t>(s.value().map), p});
    m_doc.select(picked, mode);
    return say("selected " + std::to_string(m_doc.selection().points.size()) + " points and " +
               std::to_string(m_doc.selection().pixels.size()) + " invalid pixels");
  }

  document::Document& m_doc;
  bool m_quiet;
  const std::vector<ScriptWord>* m_line = nullptr;  // the line being run
  std::optional<std::uint32_t> m_current;
};

}  // namespace

core::Status runOpsScript(document::Document& document, const std::string& path, bool quiet) {
  std::ifstream in(path);
  if (!in) return core::makeError(core::ErrorCode::IoFailure, "cannot open the script", path);
  Interpreter interpreter(document, quiet);
  std::string line;
  for (std::uint64_t number = 1; std::getline(in, line); ++number) {
    auto w = splitScriptLine(line);
    if (w && w.value().empty()) continue;
    if (auto s = w ? interpreter.run(w.value()) : core::Status(w.error()); !s) {
      core::Error e = s.error();
      if (!e.path.empty()) e.message = e.describe();  // a file the line named: keep its position too
      e.path = path;
      e.line = number;
      e.byteOffset.reset();
      return e;
    }
  }
  return {};
}

}  // namespace pcan::cli
