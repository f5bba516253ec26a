#pragma once
// Test helpers: node processes (posix_spawn, output to a file), a random DDS domain per test,
// participants that stay on this machine.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;

namespace spot_bridge_test {

inline int RandomDomain() {
  std::random_device rd;
  return 1 + static_cast<int>(rd() % 200);  // 1..200: never ROS's default 0
}

inline std::string TestDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(SPOT_BRIDGE_TEST_OUT) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

struct Child {
  pid_t pid = -1;
  std::string log;
  int wait(double timeout_s = 30.0) {  // exit code, 128 + signal, or -1 on timeout
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      int st = 0;
      if (waitpid(pid, &st, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      if (std::chrono::steady_clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  int stop(double timeout_s = 10.0) {
    if (pid > 0) kill(pid, SIGINT);
    const int rc = wait(timeout_s);
    if (rc == -1 && pid > 0) {
      kill(pid, SIGKILL);
      wait(5.0);
    }
    return rc;
  }
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      int st;
      waitpid(pid, &st, 0);
    }
  }
  std::string output() const {
    std::ifstream f(log);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
};

inline void Start(Child& c, const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + exe);
  c.log = log;
}

inline std::string Node(const std::string& name) { return std::string(SPOT_BRIDGE_BIN) + "/" + name; }

inline nlohmann::json ReadJson(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  return nlohmann::json::parse(f, nullptr, false);
}

}  // namespace spot_bridge_test
