#pragma once
/// @file
/// Small helpers the planner's bench CLIs share (footstep_families, footstep_replan).

#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <spot_io/stats.h>
#include <spot_io/split_list.h>

namespace footstep_planner::bench {

/// Linear-interpolated quantile q in [0, 1] of `v` (NaN for none).
using spot_io::Quantile;


/// The process's CPU time (CLOCK_PROCESS_CPUTIME_ID), ms.
inline double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

}  // namespace footstep_planner::bench
