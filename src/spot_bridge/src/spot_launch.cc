// spot_launch: runs a launch description (JSON in share/spot_bridge/launch/) as one process per
// node (posix_spawn), each node's output line by line prefixed with "[name] ", SIGINT/SIGTERM
// forwarded to every node, everything shut down (SIGINT, then SIGKILL after
// --shutdown-timeout) when a required node exits or a node that may not restart fails. Nodes
// marked "restart" in the description are started again after a failure (at most max_restarts).
//   spot_launch pipeline [--terrain T.json] --out DIR [--domain N] [--transport shm|udp]
//               [--lockstep|--realtime] [--launch-dir D] [--bin-dir D] [--kill NAME:S]
// Writes DIR/summary.json: spot_sim's summary of the run (as spot_pipeline) with "pipeline"
// (stages and their numbers, from the nodes' reports), "processes" [{name, pid, pids,
// exit_code, signal, restarts, participant_ids}] and "dds" (every node's endpoints: topic, type,
// samples, matches; replaced_shm_ports: shm_ports.h); the
// nodes write terrain.json, plan.json, plan.svg, gait.json, gait.svg, sim.csv, sim_summary.json,
// nodes/*.json, run.mcap; when the robot ran, DIR/replay.html (spot_view's replay, as
// spot_pipeline's run folders have it) is made from them after summary.json.
// Exit codes as spot_pipeline's: 0 arrived, 3 a stage failed (no plan, no gait, Spot did not
// arrive), 4 time limit (a node timed out), 2 bad input, 1 internal error (a node crashed).
// --kill NAME:S (fault injection for tests): SIGKILL node NAME S seconds after the start.
//
// Participant ids: every process started gets its own DDS participant id (--participant-id:
// the nodes in description order 0, 1, ..., every restart the next unused one), never the id of
// a process that died in this run. Left to Fast DDS, a restarted node takes the lowest id whose
// ports are free, which is its dead predecessor's, and with the shared-memory transport (unicast
// between the nodes is shared memory only, dds.h) it can then stay deaf for good: Fast DDS 2.9
// finds the dead process's port segment unlocked ("zombie"), unlinks it and creates a new one
// under the same name, while every live process that had written to the old port keeps its
// mapping of the old segment and keeps pushing into it. A live writer drops its mapping only when
// its shared-memory watchdog flags the old port, which it does only for a listener that died
// *waiting* (a frozen wait counter); a receive thread killed while it was processing a message
// is never flagged. Killed in discovery processing (the planner 1.5 s in, while the six nodes
// discover each other), the restarted node matches no endpoint; killed in data processing, it
// matches but never gets a sample (spot_bridge_test Restart.*, reproduced deterministically; the
// launch test's flake). A fresh id has fresh ports that no live process has mapped.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spot_io/file.h>
#include <spot_io/json.h>
#include <spot_io/run_folder.h>
#include <spot_view/replay.h>

#include "dds.h"
#include "node_common.h"
#include "shm_ports.h"

extern char** environ;

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

volatile sig_atomic_t g_signal = 0;
extern "C" void OnSignal(int s) { g_signal = s; }

struct NodeSpec {
  std::string name, executable;
  std::vector<std::string> args;
  bool required = false, restart = false;
  int max_restarts = 3;
};

struct Proc {
  NodeSpec spec;
  pid_t pid = -1;
  int out_fd = -1;
  std::string buffer;
  bool running = false;
  std::optional<int> exit_code, signal;
  int restarts = 0;
  std::vector<pid_t> pids;
  int participant_id = -1;            ///< of the running (or last) process
  std::vector<int> participant_ids;   ///< one per process started, as pids
};

std::string ExeDir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::vector<NodeSpec> LoadDescription(const std::string& path, const std::map<std::string, std::vector<std::string>>& subst) {
  const json j = spot_io::ReadJsonFile(path, "launch description");
  if (!j.is_object() || !j.contains("nodes") || !j["nodes"].is_array() || j["nodes"].empty()) {
    throw std::invalid_argument(path + ": /nodes must be a non-empty array");
  }
  std::vector<NodeSpec> out;
  for (std::size_t i = 0; i < j["nodes"].size(); ++i) {
    const json& n = j["nodes"][i];
    const std::string where = path + ": /nodes/" + std::to_string(i);
    if (!n.is_object() || !n.contains("name") || !n["name"].is_string() || !n.contains("executable") ||
        !n["executable"].is_string()) {
      throw std::invalid_argument(where + ": needs string fields name and executable");
    }
    NodeSpec s;
    s.name = n["name"];
    s.executable = n["executable"];
    if (s.executable.find('/') != std::string::npos) throw std::invalid_argument(where + "/executable: a bare program name");
    auto flag = [&](const char* key) {
      if (!n.contains(key)) return false;
      if (!n[key].is_boolean()) throw std::invalid_argument(where + "/" + key + ": expected true or false");
      return n[key].get<bool>();
    };
    s.required = flag("required");
    s.restart = flag("restart");
    if (n.contains("max_restarts")) {
      if (!n["max_restarts"].is_number_integer() || n["max_restarts"].get<long long>() < 0 ||
          n["max_restarts"].get<long long>() > 100) {
        throw std::invalid_argument(where + "/max_restarts: expected an integer 0..100");
      }
      s.max_restarts = n["max_restarts"].get<int>();
    }
    if (n.contains("args") && !n["args"].is_array()) throw std::invalid_argument(where + "/args: expected an array of strings");
    for (const json& a : n.value("args", json::array())) {
      if (!a.is_string()) throw std::invalid_argument(where + "/args: strings only");
      std::string arg = a;
      auto it = subst.find(arg);
      if (it != subst.end()) {
        s.args.insert(s.args.end(), it->second.begin(), it->second.end());
        continue;
      }
      for (const auto& [k, v] : subst) {
        if (v.size() != 1) continue;
        for (std::size_t pos; (pos = arg.find(k)) != std::string::npos;) arg.replace(pos, k.size(), v[0]);
      }
      s.args.push_back(arg);
    }
    for (const NodeSpec& o : out) {
      if (o.name == s.name) throw std::invalid_argument(where + "/name: '" + s.name + "' twice");
    }
    out.push_back(s);
  }
  return out;
}

void spawn(Proc& p, int participant_id, const std::string& bin_dir, std::vector<std::string> common) {
  common.insert(common.end(), {"--participant-id", std::to_string(participant_id)});
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Own process group: a terminal's Ctrl-C reaches the launcher, which forwards it.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const std::string exe = (fs::path(bin_dir) / p.spec.executable).string();
  std::vector<std::string> args = {exe};
  args.insert(args.end(), p.spec.args.begin(), p.spec.args.end());
  args.insert(args.end(), common.begin(), common.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
  }
  p.pid = pid;
  p.pids.push_back(pid);
  p.participant_id = participant_id;
  p.participant_ids.push_back(participant_id);
  p.out_fd = fds[0];
  p.running = true;
  p.exit_code.reset();
  p.signal.reset();
}

void FlushLines(Proc& p, bool all) {
  std::size_t pos;
  while ((pos = p.buffer.find('\n')) != std::string::npos) {
    std::cout << "[" << p.spec.name << "] " << p.buffer.substr(0, pos) << "\n";
    p.buffer.erase(0, pos + 1);
  }
  if (all && !p.buffer.empty()) {
    std::cout << "[" << p.spec.name << "] " << p.buffer << "\n";
    p.buffer.clear();
  }
  std::cout.flush();
}

void ReadOutput(std::vector<Proc>& procs, int timeout_ms) {
  std::vector<pollfd> pfds;
  std::vector<Proc*> owners;
  for (Proc& p : procs) {
    if (p.out_fd >= 0) {
      pfds.push_back({p.out_fd, POLLIN, 0});
      owners.push_back(&p);
    }
  }
  if (pfds.empty()) {
    usleep(static_cast<useconds_t>(timeout_ms) * 1000);
    return;
  }
  if (poll(pfds.data(), pfds.size(), timeout_ms) <= 0) return;
  for (std::size_t i = 0; i < pfds.size(); ++i) {
    if (!(pfds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    char buf[4096];
    const ssize_t n = read(pfds[i].fd, buf, sizeof buf);
    if (n > 0) {
      owners[i]->buffer.append(buf, static_cast<std::size_t>(n));
      FlushLines(*owners[i], false);
    } else {
      close(owners[i]->out_fd);
      owners[i]->out_fd = -1;
      FlushLines(*owners[i], true);
    }
  }
}

json ReadReport(const fs::path& p) {
  try {
    return spot_io::ReadJsonFile(p.string(), "node report");
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_launch: the stack as DDS processes from a launch description"};
  std::string description, terrain, out_dir, transport = "shm", launch_dir, bin_dir, kill_spec;
  int domain = 0;
  bool lockstep = false, realtime = false;
  double shutdown_timeout = 5.0;
  app.add_option("description", description, "launch description: a name in --launch-dir (pipeline) or a .json path")->required();
  app.add_option("--terrain", terrain, "terrain JSON (default: the built-in default terrain)");
  app.add_option("--out", out_dir, "run folder")->required();
  app.add_option("--domain", domain, "DDS domain id, 0..232")->check(CLI::Range(0, 232));
  app.add_option("--transport", transport, "shm or udp (both stay on 127.0.0.1)")->check(CLI::IsMember({"shm", "udp"}));
  auto* ls = app.add_flag("--lockstep", lockstep, "the robot steps only on the controller's command (default)");
  app.add_flag("--realtime", realtime, "wall-clock paced robot")->excludes(ls);
  app.add_option("--launch-dir", launch_dir, "folder of the launch descriptions (default: <prefix>/share/spot_bridge/launch)");
  app.add_option("--bin-dir", bin_dir, "folder of the node executables (default: spot_launch's own)");
  app.add_option("--shutdown-timeout", shutdown_timeout, "s between SIGINT and SIGKILL at shutdown, [0.1, 60]")
      ->check(spot_bridge::FiniteRange(0.1, 60.0));
  app.add_option("--kill", kill_spec, "fault injection: NAME:S sends SIGKILL to node NAME S s after the start");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const std::string self = ExeDir();
  if (bin_dir.empty()) bin_dir = self;
  if (launch_dir.empty()) launch_dir = (fs::path(self) / ".." / "share" / "spot_bridge" / "launch").string();
  const std::string desc_path = description.size() > 5 && description.substr(description.size() - 5) == ".json"
                                    ? description : (fs::path(launch_dir) / (description + ".json")).string();
  std::string kill_name;
  double kill_after = 0.0;
  if (!kill_spec.empty()) {
    const auto colon = kill_spec.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no ':'");
      kill_name = kill_spec.substr(0, colon);
      std::size_t used = 0;
      kill_after = std::stod(kill_spec.substr(colon + 1), &used);
      if (used != kill_spec.size() - colon - 1 || !(kill_after >= 0 && kill_after <= 3600)) throw std::invalid_argument("range");
    } catch (const std::exception&) {
      std::cerr << "spot_launch: --kill: expected NAME:S with S in [0, 3600], got '" << kill_spec << "'\n";
      return 2;
    }
  }
  if (!terrain.empty() && !fs::is_regular_file(terrain)) {
    std::error_code ec;
    const bool exists = fs::exists(terrain, ec);
    std::cerr << "spot_launch: --terrain: " << (exists ? "not a regular file" : "no such file")
              << " '" << terrain << "'\n";
    return 2;
  }
  // The run folder is one unit (spot_io::RunFolder, as spot_pipeline's): the nodes write into a
  // staging folder beside --out, moved into place when the run ends; a previous run is kept as
  // --out.prev; a second launcher on the same --out is refused. Everything is checked before
  // the folder is made, so a bad input writes nothing.
  auto substitutions = [&](const fs::path& dir) {
    return std::map<std::string, std::vector<std::string>>{
        {"{out}", {dir.string()}},
        {"{terrain_args}", terrain.empty() ? std::vector<std::string>{} : std::vector<std::string>{"--terrain", terrain}},
        {"{time_mode}", {realtime ? "--realtime" : "--lockstep"}}};
  };
  std::vector<Proc> procs;
  std::optional<spot_io::RunFolder> folder;
  try {
    for (const NodeSpec& s : LoadDescription(desc_path, substitutions(out_dir))) {
      Proc p;
      p.spec = s;
      if (!fs::is_regular_file(fs::path(bin_dir) / s.executable)) {
        std::cerr << "spot_launch: " << desc_path << ": node " << s.name << ": no executable "
                  << (fs::path(bin_dir) / s.executable).string() << "\n";
        return 2;
      }
      procs.push_back(p);
    }
    // Every process of the run its own participant id (the header's "Participant ids").
    int ids_needed = 0;
    for (const Proc& p : procs) ids_needed += 1 + (p.spec.restart ? p.spec.max_restarts : 0);
    if (ids_needed - 1 > spot_bridge::MaxParticipantId(domain)) {
      std::cerr << "spot_launch: " << desc_path << ": the nodes and their restarts need " << ids_needed
                << " DDS participant ids, domain " << domain << " has " << spot_bridge::MaxParticipantId(domain) + 1 << "\n";
      return 2;
    }
    if (!kill_name.empty() && std::none_of(procs.begin(), procs.end(), [&](const Proc& p) { return p.spec.name == kill_name; })) {
      std::cerr << "spot_launch: --kill: no node named '" << kill_name << "' in " << desc_path << "\n";
      return 2;
    }
    try {
      folder.emplace(spot_io::RunFolder::Begin(out_dir));
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("--out: ") + e.what());
    }
    fs::create_directories(fs::path(folder->staging()) / "nodes");
    // The same description, now with the staging folder for {out}.
    const std::vector<NodeSpec> staged = LoadDescription(desc_path, substitutions(folder->staging()));
    if (staged.size() != procs.size()) throw std::runtime_error(desc_path + " changed during the launch");
    for (std::size_t i = 0; i < procs.size(); ++i) procs[i].spec = staged[i];
  } catch (const std::exception& e) {
    std::cerr << "spot_launch: " << e.what() << "\n";
    return 2;
  }
  const fs::path out(folder->staging());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);
  auto common = [&](const Proc& p) {
    return std::vector<std::string>{"--domain", std::to_string(domain), "--transport", transport, "--report",
                                    (out / "nodes" / (p.spec.name + ".json")).string(), "--exit-with-parent"};
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::cout << "spot_launch: " << desc_path << ", domain " << domain << ", transport " << transport << ", "
            << (realtime ? "realtime" : "lockstep") << ", " << procs.size() << " processes\n";
  int next_participant_id = 0;
  try {
    for (Proc& p : procs) {
      spawn(p, next_participant_id++, bin_dir, common(p));
      std::cout << "spot_launch: started " << p.spec.name << " (pid " << p.pid << ", participant id "
                << p.participant_id << ")\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "spot_launch: " << e.what() << "\n";
    for (Proc& p : procs) if (p.running) kill(p.pid, SIGKILL);
    return 1;
  }
  std::optional<int> result;       // the launcher's exit code once decided
  std::string reason;
  bool killed_injected = false;
  std::optional<double> shutdown_at;
  // Checked once, when the run ends (before the nodes are stopped): which live node writes into a
  // replaced shared-memory port.
  json replaced_shm_ports = json::array();
  bool shm_checked = false;
  auto shutdown_all = [&](int sig) {
    if (!shm_checked) {
      shm_checked = true;
      for (const Proc& p : procs) {
        if (!p.running) continue;
        for (const std::string& seg : spot_bridge::ReplacedShmPorts(p.pid)) {
          std::cout << "spot_launch: warning: " << p.spec.name << " (pid " << p.pid << ") still writes into "
                    << seg << ", a shared-memory port a live participant has replaced since: what it sends there is lost\n";
          replaced_shm_ports.push_back({{"node", p.spec.name}, {"pid", p.pid}, {"segment", seg}});
        }
      }
    }
    for (Proc& p : procs) {
      if (p.running) kill(p.pid, sig);
    }
  };
  for (;;) {
    ReadOutput(procs, 20);
    if (g_signal && !shutdown_at) {
      std::cout << "spot_launch: " << strsignal(g_signal) << ": forwarding to every node\n";
      shutdown_all(g_signal);
      shutdown_at = elapsed();
      if (!result) {
        result = 1;
        reason = std::string("interrupted (") + strsignal(g_signal) + ")";
      }
    }
    if (!kill_name.empty() && !killed_injected && elapsed() >= kill_after) {
      for (Proc& p : procs) {
        if (p.spec.name == kill_name && p.running) {
          std::cout << "spot_launch: --kill: SIGKILL to " << p.spec.name << " (pid " << p.pid << ")\n";
          kill(p.pid, SIGKILL);
        }
      }
      killed_injected = true;
    }
    for (Proc& p : procs) {
      if (!p.running) continue;
      int status = 0;
      if (waitpid(p.pid, &status, WNOHANG) != p.pid) continue;
      p.running = false;
      if (WIFEXITED(status)) p.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) p.signal = WTERMSIG(status);
      const std::string how = p.exit_code ? "exit code " + std::to_string(*p.exit_code)
                                          : std::string("signal ") + std::to_string(*p.signal) + " (" + strsignal(*p.signal) + ")";
      std::cout << "spot_launch: " << p.spec.name << " (pid " << p.pid << ") ended: " << how << "\n";
      if (shutdown_at) continue;
      const bool failed = !p.exit_code || *p.exit_code != 0;
      if (p.spec.required) {
        result = p.exit_code ? (*p.exit_code <= 4 ? *p.exit_code : 1) : 1;
        if (failed) reason = "required node " + p.spec.name + " ended with " + how;
        std::cout << "spot_launch: required node " << p.spec.name << " ended: shutting down\n";
        shutdown_all(SIGINT);
        shutdown_at = elapsed();
      } else if (failed && p.spec.restart && p.restarts < p.spec.max_restarts) {
        ++p.restarts;
        if (p.out_fd >= 0) {
          close(p.out_fd);
          p.out_fd = -1;
        }
        try {
          spawn(p, next_participant_id++, bin_dir, common(p));
          std::cout << "spot_launch: restarted " << p.spec.name << " (pid " << p.pid << ", restart " << p.restarts
                    << ", participant id " << p.participant_id << ")\n";
        } catch (const std::exception& e) {
          std::cerr << "spot_launch: " << e.what() << "\n";
        }
      } else if (failed) {
        result = p.exit_code && *p.exit_code >= 2 && *p.exit_code <= 4 ? *p.exit_code : 1;
        reason = "node " + p.spec.name + " ended with " + how;
        std::cout << "spot_launch: " << reason << ": shutting down\n";
        shutdown_all(SIGINT);
        shutdown_at = elapsed();
      }
    }
    const bool any = std::any_of(procs.begin(), procs.end(), [](const Proc& p) { return p.running; });
    if (!any) break;
    if (shutdown_at && elapsed() - *shutdown_at > shutdown_timeout) {
      std::cout << "spot_launch: nodes still running " << shutdown_timeout << " s after the shutdown: SIGKILL\n";
      shutdown_all(SIGKILL);
      shutdown_at = elapsed() + 1e9;  // once
    }
  }
  for (int i = 0; i < 20; ++i) ReadOutput(procs, 5);

  // ---- summary.json
  json reports = json::object();
  for (const Proc& p : procs) reports[p.spec.name] = ReadReport(out / "nodes" / (p.spec.name + ".json"));
  json summary;
  try {
    summary = spot_io::ReadJsonFile((out / "sim_summary.json").string(), "robot summary");
  } catch (const std::exception&) {
    summary = {{"status", "failed"}, {"success", false}, {"failure_reason", reason.empty() ? "the robot wrote no summary" : reason}};
  }
  int code = result.value_or(1);
  auto rep = [&](const std::string& n, const std::string& k) -> json {
    const json& r = reports[n];
    return r.is_object() && r.contains(k) ? r[k] : json(nullptr);
  };
  json stages = json::array();
  auto stage = [&](const std::string& name, const std::string& node, const json& ok) {
    const json& r = reports[node];
    stages.push_back({{"name", name}, {"node", node},
                      {"status", ok.is_boolean() ? (ok.get<bool>() ? "ok" : "failed") : "not_run"},
                      {"ms", r.is_object() ? r.value("ms", 0.0) : 0.0},
                      {"message", r.is_object() ? r.value("message", "") : ""}});
  };
  const json plan = rep("planner", "plan"), gait = rep("trajectory", "gait"), traj = rep("trajectory", "trajectory"),
             sim = rep("robot", "sim");
  stage("plan", "planner", plan.is_object() ? json(plan.value("status", "") == "optimal" || plan.value("status", "") == "feasible") : json(nullptr));
  stage("gait", "trajectory", gait.is_object() ? json(gait["message"].is_null()) : json(nullptr));
  stage("trajectory", "trajectory", traj.is_object() ? json(true) : json(nullptr));
  stage("sim", "robot", sim.is_object() ? json(sim.value("arrived", false)) : json(nullptr));
  json pipeline = {{"tracker", "gait"}, {"arrived", code == 0 && summary.value("success", false)},
                   {"launcher", "spot_launch"}, {"description", desc_path},
                   {"mode", realtime ? "realtime" : "lockstep"}, {"exit_code", code},
                   {"failure", reason.empty() ? json(nullptr) : json(reason)},
                   {"total_ms", elapsed() * 1e3}, {"stages", stages}, {"plan", plan}, {"gait", gait},
                   {"trajectory", traj}, {"sim", sim},
                   {"options", {{"terrain", terrain.empty() ? "<built-in default terrain>" : terrain}}}};
  summary["pipeline"] = pipeline;
  json processes = json::array();
  for (const Proc& p : procs) {
    processes.push_back({{"name", p.spec.name}, {"pid", p.pid}, {"pids", p.pids},
                         {"exit_code", p.exit_code ? json(*p.exit_code) : json(nullptr)},
                         {"signal", p.signal ? json(*p.signal) : json(nullptr)},
                         {"restarts", p.restarts}, {"required", p.spec.required},
                         {"participant_ids", p.participant_ids}});
  }
  summary["processes"] = processes;
  json dds = {{"domain", domain}, {"transport", transport}, {"nodes", json::object()}};
  for (const Proc& p : procs) dds["nodes"][p.spec.name] = rep(p.spec.name, "dds");
  dds["robot"] = {{"commands_accepted", rep("robot", "commands_accepted")},
                  {"commands_rejected", rep("robot", "commands_rejected")},
                  {"watchdog_trips", rep("robot", "watchdog_trips")},
                  {"lockstep_wait_s", rep("robot", "lockstep_wait_s")}};
  dds["controller_rate_hz"] = rep("controller", "rate_hz");
  dds["replaced_shm_ports"] = replaced_shm_ports;
  summary["dds"] = dds;
  try {
    spot_io::WriteJsonFile((out / "summary.json").string(), summary, 1);
  } catch (const std::exception& e) {
    std::cerr << "spot_launch: cannot write summary.json: " << e.what() << "\n";
    return 1;
  }
  // The replay (spot_view) of the folder's sim.csv, summary.json, terrain.json and plan.json.
  if (fs::exists(out / "sim.csv") && fs::exists(out / "terrain.json")) {
    try {
      const spot_view::ReplayResult r = spot_view::WriteReplay(out.string());
      std::cout << "spot_launch: replay " << (fs::path(out_dir) / fs::path(r.path).filename()).string() << " (" << r.log_rows << " samples)\n";
    } catch (const std::exception& e) {
      std::cerr << "spot_launch: cannot write replay.html: " << e.what() << "\n";
      if (code == 0) code = 1;
    }
  }
  try {
    folder->Commit();
  } catch (const std::exception& e) {
    std::cerr << "spot_launch: cannot move the run into place: " << e.what() << "\n";
    return 1;
  }
  if (!folder->previous().empty()) std::cout << "spot_launch: the previous run is now " << folder->previous() << "\n";
  std::cout << "spot_launch: " << (code == 0 ? "Spot ARRIVED" : "failed: " + (reason.empty() ? summary.value("failure_reason", std::string("?")) : reason))
            << " (exit " << code << "), " << (fs::path(out_dir) / "summary.json").string() << "\n";
  return code;
}
