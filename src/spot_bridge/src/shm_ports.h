#pragma once
/// @file
/// Fast DDS 2.9 shared-memory ports as a process sees them, for the launcher's check that no node
/// writes into a replaced port (spot_launch.cc, "Participant ids"). Linux: /proc/PID/maps and
/// /proc/locks, read only (no lock is taken, no segment opened).

#include <sys/types.h>

#include <string>
#include <vector>

namespace spot_bridge {

/// Whether a live process holds the flock of `lock_path` (Fast DDS's "<port segment>_el": the
/// port's listener holds it while it lives), from /proc/locks.
[[nodiscard]] bool FlockHeld(const std::string& lock_path);

/// The shared-memory port segments that process `pid` still maps although their name was
/// unlinked while a live participant owns the port again ("/dev/shm/fastrtps_port7412 (deleted)"
/// in /proc/PID/maps and someone holds "/dev/shm/fastrtps_port7412_el"): Fast DDS replaced the
/// port under the same name and this process kept the old segment, which nobody reads, so what
/// it sends that port is lost. Empty in a healthy run (a replaced port of a participant that
/// died and was not taken over by a live one is harmless). Sorted, no duplicates; empty if the
/// process is gone.
[[nodiscard]] std::vector<std::string> ReplacedShmPorts(pid_t pid);

}  // namespace spot_bridge
