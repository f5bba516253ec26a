#pragma once
// Internal: a wall-clock deadline (steady_clock), shared by every phase of a solve.

#include <chrono>
#include <cmath>
#include <limits>

namespace gcs::internal {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// No deadline.
  Deadline() = default;
  /// `seconds` from now (infinity: none).
  explicit Deadline(double seconds) {
    if (std::isfinite(seconds)) {
      end_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
      finite_ = true;
    }
  }
  [[nodiscard]] bool finite() const { return finite_; }
  /// Seconds left (negative once past; +inf without a deadline).
  [[nodiscard]] double remaining() const {
    if (!finite_) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(end_ - Clock::now()).count();
  }
  [[nodiscard]] bool expired() const { return finite_ && Clock::now() >= end_; }

 private:
  Clock::time_point end_{};
  bool finite_ = false;
};

}  // namespace gcs::internal
