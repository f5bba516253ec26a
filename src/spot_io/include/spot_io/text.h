#pragma once
/// @file
/// Escaping of untrusted text (stone names, file names) embedded in SVG/XML and in messages.

#include <cstddef>
#include <string>
#include <string_view>

namespace spot_io {

/// Text safe inside XML character data and attribute values: & < > " ' become entities; bytes
/// XML 1.0 forbids (control characters other than tab, newline, carriage return) and bytes
/// that are not valid UTF-8 become '?'.
[[nodiscard]] std::string EscapeXml(std::string_view text);

/// Text safe to print in a one-line message: control characters and invalid UTF-8 bytes become
/// \xNN; text longer than max_bytes is cut (at a character boundary) and ends in
/// "... (N bytes)".
[[nodiscard]] std::string Printable(std::string_view text, std::size_t max_bytes = 80);

}  // namespace spot_io
