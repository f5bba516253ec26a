#include "spot_io/json.h"

#include <algorithm>

namespace spot_io {
namespace {

// Drops nlohmann's "[json.exception.parse_error.101] " tag.
std::string StripExceptionTag(const std::string& what) {
  if (!what.empty() && what.front() == '[') {
    const std::size_t end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

}  // namespace

nlohmann::json ParseJson(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
    std::size_t line = 1, line_start = 0;
    for (std::size_t i = 0; i + 1 < byte; ++i) {
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    const std::size_t column = byte > line_start ? byte - line_start : 1;
    throw IoError(file, "invalid JSON at line " + std::to_string(line) + ", column " +
                            std::to_string(column) + " (byte " + std::to_string(e.byte) +
                            "): " + StripExceptionTag(e.what()));
  } catch (const nlohmann::json::exception& e) {
    throw IoError(file, "invalid JSON: " + StripExceptionTag(e.what()));
  }
}

nlohmann::json ReadJsonFile(const std::string& path, const std::string& what,
                            std::size_t max_bytes) {
  return ParseJson(ReadFile(path, what, max_bytes), path);
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j, int indent) {
  std::string text;
  try {
    text = j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path, "cannot write JSON: " + StripExceptionTag(e.what()));
  }
  WriteFileAtomically(path, text);
}

}  // namespace spot_io
