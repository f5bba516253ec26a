#pragma once
/// @file
/// CPU time of the calling thread, the one clock every stage's statistics and benchmark use
/// (the machine is shared: wall time is noisy, a thread's CPU time is not).

namespace spot_io {

/// CPU time consumed by the calling thread so far (CLOCK_THREAD_CPUTIME_ID), s.
[[nodiscard]] double ThreadCpuSeconds();

/// ThreadCpuSeconds() in ms.
[[nodiscard]] inline double ThreadCpuMs() { return 1e3 * ThreadCpuSeconds(); }

}  // namespace spot_io
