#include "node_common.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <spot_io/file.h>
#include <spot_io/json.h>

namespace spot_bridge {

std::atomic<bool> g_stop{false};

namespace {
extern "C" void OnStop(int) { g_stop.store(true); }
}  // namespace

void InstallStopHandlers() {
  std::signal(SIGINT, OnStop);
  std::signal(SIGTERM, OnStop);
}

void AddCommonOptions(CLI::App& app, NodeCommon& c) {
  app.add_option("--domain", c.domain, "DDS domain id (ROS_DOMAIN_ID), 0..232")
      ->check(CLI::Range(0, 232));
  app.add_option("--transport", c.transport, "shm (shared memory + UDP on 127.0.0.1) or udp (UDP on 127.0.0.1)")
      ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--participant-id", c.participant_id,
                 "DDS participant id (fixes the unicast ports), -1..119 (-1: the lowest free one)")
      ->check(CLI::Range(-1, 119));
  app.add_option("--report", c.report, "write the node's report (JSON) here when it ends");
  app.add_option("--wait-timeout", c.wait_timeout, "s to wait for an input topic, [0.001, 3600]")
      ->check(FiniteRange(1e-3, 3600.0));
  app.add_flag("--exit-with-parent", c.exit_with_parent,
               "end (SIGTERM) when the parent process dies (spot_launch passes it)");
  app.callback([&c]() {
    if (c.participant_id > MaxParticipantId(c.domain)) {
      throw CLI::ValidationError("--participant-id", "expected -1.." + std::to_string(MaxParticipantId(c.domain)) +
                                                         " on domain " + std::to_string(c.domain) + ", got " +
                                                         std::to_string(c.participant_id));
    }
    if (!c.report.empty()) {
      try {
        spot_io::CheckOutputs({{"--report", c.report}});
      } catch (const std::exception& e) {
        throw CLI::ValidationError("--report", e.what());
      }
    }
    if (c.exit_with_parent) {
      const pid_t parent = getppid();
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) std::raise(SIGTERM);  // the parent died before prctl
    }
  });
}

CLI::Validator FiniteRange(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, text](std::string& value) -> std::string {
        const char* begin = value.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (value.empty() || end != begin + value.size() || !std::isfinite(v) || v < lo || v > hi) {
          return "Value " + value + " is not a finite number in " + text;
        }
        return std::string();
      },
      text);
}

ParticipantOptions MakeParticipantOptions(const NodeCommon& c, const std::string& node_name) {
  ParticipantOptions o;
  o.domain = c.domain;
  o.transport = ParseTransport(c.transport);
  o.name = node_name;
  o.participant_id = c.participant_id;
  return o;
}

NodeReport::NodeReport(std::string node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

int NodeReport::finish(int code, const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "%s: %s\n", node_.c_str(), message.c_str());
  if (path_.empty()) return code;
  nlohmann::json j = extra_;
  j["node"] = node_;
  j["exit_code"] = code;
  j["message"] = message;
  j["ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  nlohmann::json dds = nlohmann::json::array();
  for (const EndpointStats& e : endpoints_) {
    dds.push_back({{"topic", e.topic}, {"type", e.type}, {"kind", e.writer ? "writer" : "reader"},
                   {"samples", e.samples}, {"matched", e.matched}});
  }
  j["dds"] = dds;
  try {
    spot_io::WriteJsonFile(path_, j, 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: cannot write the report %s: %s\n", node_.c_str(), path_.c_str(), e.what());
    return code == 0 ? 1 : code;
  }
  return code;
}

}  // namespace spot_bridge
