#include "cli/ops_script.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cli/number_lists.h"
#include "cli/select_tools.h"
#include "selection/combine.h"

namespace pcan::cli {

namespace {

// Splits a line into words; "double quotes" keep spaces inside one word. '#' starts a comment.
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::string current;
  bool quoted = false, any = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
      any = true;
    } else if (!quoted && c == '#') {
      break;
    } else if (!quoted && (c == ' ' || c == '\t' || c == '\r')) {
      if (any) out.push_back(std::move(current));
      current.clear();
      any = false;
    } else {
      current += c;
      any = true;
    }
  }
  if (any) out.push_back(std::move(current));
  return out;
}

std::string joined(const std::vector<std::string>& w, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < w.size(); ++i) s += (i > from ? " " : "") + w[i];
  return s;
}

// The temporary selection: points, and invalid pixels of any map.
struct Temporary {
  std::vector<std::uint32_t> points;
  std::vector<core::InvalidPixelRef> pixels;
};

std::vector<core::InvalidPixelRef> combinePixels(const std::vector<core::InvalidPixelRef>& a,
                                                 const std::vector<core::InvalidPixelRef>& b,
                                                 selection::CombineMode mode) {
  std::vector<core::InvalidPixelRef> out;
  switch (mode) {
    case selection::CombineMode::Replace: return b;
    case selection::CombineMode::Add:
      std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), annotation::pixelBefore);
      break;
    case selection::CombineMode::Subtract:
      std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), annotation::pixelBefore);
      break;
    case selection::CombineMode::Intersect:
      std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), annotation::pixelBefore);
      break;
  }
  return out;
}

class Interpreter {
 public:
  Interpreter(session::AnnotationSession& s, bool quiet) : m_session(s), m_quiet(quiet) {}

  // One line's words; an error message (no position) when it fails.
  core::Status run(const std::vector<std::string>& w) {
    const std::string& op = w[0];
    annotation::Annotation& a = m_session.annotation();
    if (op == "create") {
      std::optional<annotation::GroupAttributes> attributes;
      if (w.size() > 1) {
        attributes.emplace();
        attributes->name = joined(w, 1);
        attributes->colour = annotation::defaultColour(a.nextGroupId());
      }
      auto id = a.createGroup(std::move(attributes));
      if (!id) return id.error();
      m_current = id.value();
      return say("group " + std::to_string(id.value()) + " (" + a.group(id.value())->attributes.name + ")");
    }
    if (op == "delete") return withGroups(w, 1, [&](auto ids) { return each(ids, [&](auto id) { return a.deleteGroup(id); }); });
    if (op == "clear") {
      auto kept = a.clearAll();
      if (!kept) return kept.error();
      return say("cleared; " + std::to_string(kept.value()) + " locked groups kept");
    }
    if (op == "rename") {
      if (w.size() < 3) return wrong("rename GROUP NAME");
      return withGroups(w, 1, [&](auto ids) { return each(ids, [&](auto id) { return a.rename(id, joined(w, 2)); }); }, 1);
    }
    if (op == "label" || op == "unlabel") {
      if (op == "label" && w.size() < 3) return wrong("label GROUP LABEL");
      return withGroups(w, 1, [&](auto ids) { return a.setLabel(ids, op == "label" ? joined(w, 2) : ""); }, 1);
    }
    if (op == "recolour" || op == "recolor") {
      std::array<double, 3> rgb{};
      if (w.size() != 3 || !parseNumberList(w[2], rgb) ||
          std::any_of(rgb.begin(), rgb.end(), [](double c) { return c < 0 || c > 255 || c != static_cast<int>(c); })) {
        return wrong("recolour GROUP R,G,B (0 to 255)");
      }
      const core::Rgb8 colour{static_cast<std::uint8_t>(rgb[0]), static_cast<std::uint8_t>(rgb[1]),
                              static_cast<std::uint8_t>(rgb[2])};
      return withGroups(w, 1, [&](auto ids) { return each(ids, [&](auto id) { return a.setColour(id, colour); }); });
    }
    if (op == "lock" || op == "unlock") return withGroups(w, 1, [&](auto ids) { return a.setLocked(ids, op == "lock"); });
    if (op == "select-group" || op == "deselect-group") {
      return withGroups(w, 1, [&](auto ids) { return a.setSelected(ids, op == "select-group"); });
    }
    if (op == "show" || op == "hide") return withGroups(w, 1, [&](auto ids) { return a.setVisible(ids, op == "show"); });
    if (op == "primitive") return primitive(w);
    if (op == "select") return select(w);
    if (op == "clear-selection") {
      m_temporary = {};
      return say("temporary selection cleared");
    }
    if (op == "add" || op == "remove") {
      return withGroups(w, 1, [&](auto ids) -> core::Status {
        if (ids.size() != 1) return wrong(op + " takes one group");
        if (op == "add") {
          auto r = a.add(ids[0], m_temporary.points, m_temporary.pixels);
          if (!r) return r.error();
          return say("added " + std::to_string(r.value().added) + " points and " + std::to_string(r.value().pixelsAdded) +
                     " invalid pixels to group " + std::to_string(ids[0]) + "; " +
                     std::to_string(r.value().refusedLocked) + " refused (locked), " +
                     std::to_string(r.value().alreadyInGroup) + " already in it");
        }
        auto r = a.remove(ids[0], m_temporary.points, m_temporary.pixels);
        if (!r) return r.error();
        return say("removed " + std::to_string(r.value()) + " from group " + std::to_string(ids[0]));
      });
    }
    if (op == "union") {
      return withGroups(w, 1, [&](auto ids) -> core::Status {
        auto u = a.unite(ids);
        if (!u) return u.error();
        m_current = u.value();
        return say("group " + std::to_string(u.value()) + " (" + a.group(u.value())->attributes.label + ")");
      });
    }
    if (op == "undo" || op == "redo") {
      int times = 1;
      if (w.size() > 2 || (w.size() == 2 && !(std::istringstream(w[1]) >> times))) return wrong(op + " [N]");
      for (int i = 0; i < times; ++i) {
        if (auto s = op == "undo" ? a.undo() : a.redo(); !s) return s;
      }
      return say(op + " " + std::to_string(times));
    }
    if (op == "export") {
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
      if (auto s = m_session.exportAs(files[0], files[1], options); !s) return s;
      return say("exported " + files[0] + " to " + files[1]);
    }
    if (op == "save") {
      if (auto s = m_session.save(); !s) return s;
      return say("saved " + m_session.paths().glf + " and " + m_session.paths().slf);
    }
    return wrong("unknown operation " + op);
  }

 private:
  core::Status say(const std::string& what) {
    if (!m_quiet) std::printf("%s\n", what.c_str());
    return {};
  }
  static core::Error wrong(const std::string& message) {
    return core::makeError(core::ErrorCode::InvalidArgument, message);
  }
  // The groups words[from...] name: ids, names, "." (the current group), "selected" or "all".
  // `single` > 0: only the first `single` words name groups (the rest is a name or a label).
  template <typename Body>
  core::Status withGroups(const std::vector<std::string>& w, std::size_t from, Body&& body, std::size_t single = 0) {
    const annotation::Annotation& a = m_session.annotation();
    std::vector<std::uint32_t> ids;
    const std::size_t end = single > 0 ? std::min(w.size(), from + single) : w.size();
    if (from >= end) {
      if (!m_current) return wrong(w[0] + ": which group? (none created yet)");
      ids.push_back(*m_current);
    }
    for (std::size_t i = from; i < end; ++i) {
      const std::string& name = w[i];
      if (name == "all" || name == "selected") {
        for (const auto& [id, g] : a.groups()) {
          if (name == "all" || g.attributes.selected) ids.push_back(id);
        }
        continue;
      }
      if (name == ".") {
        if (!m_current) return wrong("'.' names no group yet");
        ids.push_back(*m_current);
        continue;
      }
      std::uint32_t id = 0;
      if (std::istringstream in(name); (in >> id) && in.eof()) {
        ids.push_back(id);
        continue;
      }
      const auto it = std::find_if(a.groups().begin(), a.groups().end(),
                                   [&](const auto& g) { return g.second.attributes.name == name; });
      if (it == a.groups().end()) return wrong("no group named " + name);
      ids.push_back(it->first);
    }
    if (ids.size() == 1) m_current = ids[0];
    return body(std::span<const std::uint32_t>(ids));
  }
  template <typename Body>
  static core::Status each(std::span<const std::uint32_t> ids, Body&& body) {
    for (std::uint32_t id : ids) {
      if (auto s = body(id); !s) return s;
    }
    return {};
  }
  core::Status primitive(const std::vector<std::string>& w) {
    if (w.size() < 3) return wrong("primitive GROUP none | TYPE P1,P2,... (docs/formats.md, GLF)");
    std::optional<core::Primitive> p;
    if (w[2] != "none") {
      static const std::map<std::string, core::PrimitiveType> types{{"plane", core::PrimitiveType::Plane},
                                                                    {"sphere", core::PrimitiveType::Sphere},
                                                                    {"cylinder", core::PrimitiveType::Cylinder},
                                                                    {"cone", core::PrimitiveType::Cone},
                                                                    {"torus", core::PrimitiveType::Torus}};
      const auto type = types.find(w[2]);
      if (type == types.end() || w.size() != 4) return wrong("primitive GROUP plane|sphere|cylinder|cone|torus P1,P2,...");
      p.emplace();
      p->type = type->second;
      std::vector<double> values(static_cast<std::size_t>(core::primitiveParameterCount(p->type)));
      if (!parseNumberList(w[3], values)) {
        return wrong("a " + w[2] + " takes " + std::to_string(values.size()) + " numbers");
      }
      std::copy(values.begin(), values.end(), p->parameters.begin());
    }
    return withGroups(w, 1, [&](auto ids) { return each(ids, [&](auto id) { return m_session.annotation().setPrimitive(id, p); }); }, 1);
  }
  // select [add|subtract|intersect] TOOL OPTIONS...: the select command's tools and options.
  core::Status select(const std::vector<std::string>& w) {
    std::size_t at = 1;
    selection::CombineMode mode = selection::CombineMode::Replace;
    if (w.size() > 1 && (w[1] == "add" || w[1] == "subtract" || w[1] == "intersect")) {
      mode = w[1] == "add" ? selection::CombineMode::Add
             : w[1] == "subtract" ? selection::CombineMode::Subtract
                                  : selection::CombineMode::Intersect;
      at = 2;
    }
    if (at >= w.size()) return wrong("select [add|subtract|intersect] TOOL OPTIONS... (the tools of pcannotate select)");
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
    auto s = runTool(tool, *options, m_session.dataset());
    if (!s) return s.error();
    std::vector<core::InvalidPixelRef> pixels;
    for (std::uint32_t p : s.value().invalidPixels) pixels.push_back({static_cast<std::uint16_t>(s.value().map), p});
    m_temporary.points = selection::combine(m_temporary.points, s.value().points, mode);
    m_temporary.pixels = combinePixels(m_temporary.pixels, pixels, mode);
    return say("selected " + std::to_string(m_temporary.points.size()) + " points and " +
               std::to_string(m_temporary.pixels.size()) + " invalid pixels");
  }

  session::AnnotationSession& m_session;
  bool m_quiet;
  std::optional<std::uint32_t> m_current;
  Temporary m_temporary;
};

}  // namespace

core::Status runOpsScript(session::AnnotationSession& session, const std::string& path, bool quiet) {
  std::ifstream in(path);
  if (!in) return core::makeError(core::ErrorCode::IoFailure, "cannot open the script", path);
  Interpreter interpreter(session, quiet);
  std::string line;
  for (std::uint64_t number = 1; std::getline(in, line); ++number) {
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    if (auto s = interpreter.run(w); !s) {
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
