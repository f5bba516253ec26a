#pragma once
// The MCAP format's constants that the writer and the reader share (https://mcap.dev/spec).

#include <cstddef>

namespace spot_bridge::mcap {

/// The magic at both ends of an MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr char kMagic[] = "\x89MCAP0\r\n";
inline constexpr std::size_t kMagicSize = 8;

}  // namespace spot_bridge::mcap
