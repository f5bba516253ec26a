#pragma once
/// @file
/// What every spot_bridge node shares: the DDS options on its command line (--domain,
/// --transport), the stop flag set by SIGINT/SIGTERM, and its report: `--report FILE` gets one
/// JSON object {"node", "status", "message", "ms", "dds": [endpoint statistics], ...} written
/// atomically when the node ends (the launcher merges them into summary.json).
///
/// Exit codes (as the CLIs): 0 ok, 1 internal error, 2 bad input, 3 no solution (no plan, no
/// gait, Spot did not arrive), 4 time limit (an input never arrived).

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "dds.h"

namespace spot_bridge {

/// Set by SIGINT / SIGTERM (InstallStopHandlers).
extern std::atomic<bool> g_stop;
void InstallStopHandlers();

struct NodeCommon {
  int domain = 0;
  std::string transport = "shm";
  std::string report;           ///< path of the node's report, empty: none
  double wait_timeout = 60.0;   ///< s to wait for an input topic, then exit 4
  int participant_id = -1;      ///< ParticipantOptions::participant_id (spot_launch sets it)
  bool exit_with_parent = false;  ///< SIGTERM when the parent process dies (spot_launch sets it)
};
/// Adds --domain, --transport, --participant-id, --report, --wait-timeout, --exit-with-parent,
/// and a check after parsing (a CLI::ValidationError out of app.parse(), exit 2, before any
/// work): the participant id within the domain's (MaxParticipantId), the report writable
/// (spot_io::CheckOutputs). With --exit-with-parent the node asks the kernel for SIGTERM when
/// its parent dies (PR_SET_PDEATHSIG), so a launcher killed by SIGKILL takes its nodes along.
void AddCommonOptions(CLI::App& app, NodeCommon& c);

/// A CLI11 check for a number in [lo, hi]: CLI::Range lets NaN through (every comparison with
/// NaN is false); this one requires a finite number.
CLI::Validator FiniteRange(double lo, double hi);
ParticipantOptions MakeParticipantOptions(const NodeCommon& c, const std::string& node_name);

/// The node's report.
class NodeReport {
 public:
  NodeReport(std::string node, std::string path);
  void add(const EndpointStats& s) { endpoints_.push_back(s); }
  nlohmann::json& extra() { return extra_; }
  /// Writes the report (if a path was given) and returns `code`, prints message to stderr.
  int finish(int code, const std::string& message);

 private:
  std::string node_, path_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::vector<EndpointStats> endpoints_;
  nlohmann::json extra_ = nlohmann::json::object();
};

/// Waits for one sample on a reader, stopping early on g_stop; false on timeout or stop.
template <class R, class M>
bool WaitFor(R& reader, M& msg, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!g_stop.load()) {
    if (reader.take(msg, std::chrono::milliseconds(50))) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
  }
  return false;
}

}  // namespace spot_bridge
