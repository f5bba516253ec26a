#pragma once
// Internal to spot_wbc's sources: the bound that means "none" in the NLP's bounds. Not installed.

#include <limits>

namespace spot_wbc::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace spot_wbc::internal
