#include "node_common.h"

#include <csignal>
#include <cstdio>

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
  app.add_option("--wait-timeout", c.wait_timeout, "s to wait for an input topic, (0, 3600]")
      ->check(CLI::Range(1e-3, 3600.0));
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
