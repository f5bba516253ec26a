#pragma once
/// @file
/// Base64 (RFC 4648, with padding) for the log inlined in a replay page.

#include <string>
#include <string_view>

namespace spot_view {

/// The standard alphabet, '=' padding, no line breaks.
[[nodiscard]] std::string Base64Encode(std::string_view bytes);

}  // namespace spot_view
