#pragma once
/// @file
/// The order statistics every benchmark and run summary reports (one definition, so "median" and
/// "p95" mean the same in every table).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace spot_io {

/// Quantile q in [0, 1] of `values`, linearly interpolated between order statistics (q = 0.5 of
/// an even count is the mean of the two middle values); NaN for no values or a q outside [0, 1].
[[nodiscard]] inline double Quantile(std::vector<double> values, double q) {
  if (values.empty() || !(q >= 0.0 && q <= 1.0)) return NAN;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < values.size() ? values[i] * (1.0 - f) + values[i + 1] * f : values[i];
}

/// Quantile(values, 0.5).
[[nodiscard]] inline double Median(std::vector<double> values) {
  return Quantile(std::move(values), 0.5);
}

}  // namespace spot_io
