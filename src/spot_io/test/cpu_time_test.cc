#include "spot_io/cpu_time.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace spot_io {
namespace {

// The clock counts this thread's work and not its sleep: 30 ms of sleeping adds less than 10 ms,
// a busy loop of >= 20 ms of CPU adds at least that (the loop stops on the clock itself).
TEST(CpuTime, CountsWorkNotSleep) {
  const double t0 = ThreadCpuSeconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const double slept = ThreadCpuSeconds() - t0;
  EXPECT_GE(slept, 0.0);
  EXPECT_LT(slept, 0.010);

  volatile double sink = 0.0;
  const double t1 = ThreadCpuSeconds();
  while (ThreadCpuSeconds() - t1 < 0.020) sink = sink + 1.0;
  const double busy_ms = ThreadCpuMs() - 1e3 * t1;
  EXPECT_GE(busy_ms, 20.0);
  EXPECT_LT(busy_ms, 1e4);
}

}  // namespace
}  // namespace spot_io
