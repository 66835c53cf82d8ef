#include "io/common/output_check.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

namespace pcan::io {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string extensionOf(const fs::path& p) {
  const std::string e = p.extension().string();
  return e.empty() ? e : lower(e.substr(1));
}

// The formats people and our commands name by extension; an output carrying one of them must be
// that format.
const std::map<std::string, std::string>& knownExtensions() {
  static const std::map<std::string, std::string> known{
      {"ply", "PLY"},       {"ptx", "PTX"},          {"pcf", "a packet's PCF"}, {"pmf", "a packet's PMF"},
      {"glf", "GLF"},       {"slf", "SLF"},          {"journal", "a journal"},  {"png", "PNG"},
      {"jpg", "JPEG"},      {"jpeg", "JPEG"},        {"csv", "CSV"},            {"json", "JSON"},
      {"label", "KITTI labels"}, {"e57", "E57"},     {"las", "LAS"},            {"laz", "LAZ"},
      {"pcd", "PCD"},       {"pts", "PTS"},          {"xyz", "XYZ"},            {"txt", "text"}};
  return known;
}

bool isPacketFile(const fs::path& p) {
  const std::string e = extensionOf(p);
  return e == "pcf" || e == "glf" || e == "slf" || e == "journal";
}

// A path made comparable: absolute, with "." and ".." and links of its existing part resolved.
fs::path canonicalish(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  if (!ec) return c;
  fs::path a = fs::absolute(p, ec);  // the non-throwing form: a vanished working folder is no crash
  return (ec ? p : a).lexically_normal();
}

bool sameFile(const fs::path& a, const fs::path& b) {
  if (canonicalish(a) == canonicalish(b)) return true;
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;  // hard links
}

// Whether `file` is (or would be) one of the files of the packet named by `packet`.
bool belongsToPacket(const fs::path& file, const fs::path& packet) {
  const fs::path f = canonicalish(file), p = canonicalish(packet);
  if (f.parent_path() != p.parent_path()) return false;
  const std::string stem = p.stem().string(), name = f.filename().string();
  for (const char* e : {".pcf", ".glf", ".slf", ".journal"}) {
    if (name == stem + e) return true;
  }
  const std::string prefix = stem + "_map";
  if (!name.starts_with(prefix) || extensionOf(f) != "pmf") return false;
  const std::string k = name.substr(prefix.size(), name.size() - prefix.size() - 4);
  return !k.empty() && std::all_of(k.begin(), k.end(), [](unsigned char c) { return std::isdigit(c); });
}

core::Error refused(const std::string& output, const std::string& why) {
  return core::makeError(core::ErrorCode::InvalidArgument, "refusing to write " + output + ": " + why);
}

}  // namespace

std::vector<std::string> packetFiles(const std::string& path) {
  const fs::path p(path);
  std::vector<std::string> files;
  for (const char* e : {".pcf", ".glf", ".slf", ".journal"}) {
    fs::path f = p;
    files.push_back(f.replace_extension(e).string());
  }
  std::error_code ec;
  const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (belongsToPacket(it->path(), p) && extensionOf(it->path()) == "pmf") files.push_back(it->path().string());
  }
  return files;
}

core::Status checkOutput(const std::string& output, const std::vector<std::string>& inputs, const OutputRule& rule) {
  const fs::path out(output);
  const std::string ext = extensionOf(out);
  if (auto it = knownExtensions().find(ext); it != knownExtensions().end() && ext != rule.extension) {
    return refused(output, "its extension names " + it->second + " but this writes " + std::string(rule.format) +
                               " (use ." + std::string(rule.extension) + ")");
  }
  for (const std::string& input : inputs) {
    const fs::path in(input);
    const bool inPacket = isPacketFile(in);
    if (rule.writesAnnotation && inPacket && extensionOf(out) == "pcf" && sameFile(out, fs::path(in).replace_extension(".pcf"))) {
      continue;  // the input packet itself, updated in place as Save does
    }
    if (sameFile(out, in)) return refused(output, "it is one of the inputs");
    if (inPacket && belongsToPacket(out, in)) return refused(output, "it is a file of the input packet " + input);
    if (isPacketFile(out) && belongsToPacket(in, out)) {
      return refused(output, "the packet it starts would replace the input " + input);
    }
  }
  std::error_code ec;
  if (fs::is_directory(out, ec)) return refused(output, "it is a folder");
  if (ext == "pcf" && !rule.writesAnnotation) {
    for (const char* e : {".glf", ".slf"}) {
      const fs::path annotation = fs::path(out).replace_extension(e);
      if (fs::exists(annotation, ec)) {
        return refused(output, "its annotation " + annotation.string() +
                                   " would no longer fit a new packet (remove it, or write another name)");
      }
    }
  }
  const fs::path folder = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(folder, ec)) {
    return core::makeError(core::ErrorCode::IoFailure, "cannot write " + output + ": no folder " + folder.string());
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    return core::makeError(core::ErrorCode::IoFailure, "cannot write " + output + ": folder " + folder.string() +
                                                           " is not writable");
  }
  return {};
}

}  // namespace pcan::io
