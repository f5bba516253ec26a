#pragma once
/// @file
/// Range checks of numeric options before any work (issue 15: "every numeric option checked
/// finite and in a documented range, exit 2 naming the option").

#include <initializer_list>
#include <string>

namespace spot_io {

/// One numeric option and its documented range [lo, hi] ((lo, hi] with open_low).
struct OptionRange {
  const char* option;   ///< as the user writes it, e.g. "--payload-mass"
  double value;
  double lo, hi;
  const char* unit = "";  ///< for the message, e.g. "kg" (empty: none)
  bool open_low = false;
};

/// "" if value is finite and in range, else "--payload-mass must be in [0, 100] kg, got 1e+09".
[[nodiscard]] std::string CheckOptionRange(const OptionRange& r);

/// The first problem of the list, or "".
[[nodiscard]] std::string CheckOptionRanges(std::initializer_list<OptionRange> ranges);

}  // namespace spot_io
