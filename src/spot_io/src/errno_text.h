#pragma once
// Private to spot_io's sources: the text of an errno value, for the messages of IoError.
#include <cstring>
#include <string>

namespace spot_io::internal {

inline std::string ErrnoText(int error) { return std::strerror(error); }

}  // namespace spot_io::internal
