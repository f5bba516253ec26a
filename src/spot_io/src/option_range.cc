#include "spot_io/option_range.h"

#include <cmath>
#include <cstdio>

namespace spot_io {

std::string CheckOptionRange(const OptionRange& r) {
  const bool above_low = r.open_low ? r.value > r.lo : r.value >= r.lo;
  if (std::isfinite(r.value) && above_low && r.value <= r.hi) return "";
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%s must be in %s%g, %g]%s%s, got %g", r.option,
                r.open_low ? "(" : "[", r.lo, r.hi, *r.unit ? " " : "", r.unit, r.value);
  return buffer;
}

std::string CheckOptionRanges(std::initializer_list<OptionRange> ranges) {
  for (const OptionRange& r : ranges) {
    std::string problem = CheckOptionRange(r);
    if (!problem.empty()) return problem;
  }
  return "";
}

}  // namespace spot_io
