#include "shm_ports.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace spot_bridge {

bool FlockHeld(const std::string& lock_path) {
  struct stat st {};
  if (stat(lock_path.c_str(), &st) != 0) return false;
  char dev[32];
  std::snprintf(dev, sizeof dev, "%02x:%02x:%lu", major(st.st_dev), minor(st.st_dev),
                static_cast<unsigned long>(st.st_ino));
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    std::istringstream in(line);
    std::string id, type, mode, access, pid, where;
    if (in >> id >> type >> mode >> access >> pid >> where && type == "FLOCK" && where == dev) return true;
  }
  return false;
}

std::vector<std::string> ReplacedShmPorts(pid_t pid) {
  static const std::string deleted = " (deleted)";
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::set<std::string> found;
  for (std::string line; std::getline(maps, line);) {
    const std::size_t path = line.find(" /");
    if (path == std::string::npos || line.find("/fastrtps_port", path) == std::string::npos) continue;
    if (line.size() < deleted.size() || line.compare(line.size() - deleted.size(), deleted.size(), deleted) != 0) continue;
    const std::string segment = line.substr(path + 1, line.size() - deleted.size() - path - 1);
    if (FlockHeld(segment + "_el")) found.insert(segment);
  }
  return {found.begin(), found.end()};
}

}  // namespace spot_bridge
