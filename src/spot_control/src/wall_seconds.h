#pragma once
// Internal to spot_control's sources: wall-clock seconds between two steady-clock times (the
// MPC's and the QP solver's solve-time statistics). Not installed.

#include <chrono>

namespace spot_control::internal {

inline double Seconds(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace spot_control::internal
