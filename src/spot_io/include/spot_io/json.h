#pragma once
/// @file
/// JSON helpers over nlohmann::json: parse errors with line and column, size-limited reads,
/// atomic writes.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "spot_io/file.h"

namespace spot_io {

/// Parses JSON text.
/// @param file  the file name used in the error.
/// @throws IoError (file) "invalid JSON at line L, column C (byte B): <parser message>".
[[nodiscard]] nlohmann::json ParseJson(const std::string& text, const std::string& file);

/// ReadFile(path, what, max_bytes) then ParseJson(). @throws IoError.
[[nodiscard]] nlohmann::json ReadJsonFile(const std::string& path, const std::string& what,
                                          std::size_t max_bytes = kDefaultMaxInputBytes);

/// WriteFileAtomically(path, j.dump(indent) + "\n"). Non-finite numbers are written as null
/// (nlohmann's rule). @throws IoError.
void WriteJsonFile(const std::string& path, const nlohmann::json& j, int indent = 2);

}  // namespace spot_io
