#include "spot_io/run_folder.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include "errno_text.h"

namespace spot_io {
using internal::ErrnoText;
namespace fs = std::filesystem;

struct RunFolder::State {
  std::string destination;
  std::string staging;
  std::string previous;
  std::string parent;
  RunFolderOptions options;
  int lock_fd = -1;
  bool committed = false;

  ~State() {
    if (!committed && !staging.empty()) {
      std::error_code ec;
      fs::remove_all(staging, ec);
    }
    if (lock_fd >= 0) ::close(lock_fd);  // releases the flock
  }
};

namespace {

void SyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

bool IsEmptyFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_empty(p, ec) && !ec;
}

// Moves from -> to where `to` does not exist.
void RenameOrThrow(const std::string& from, const std::string& to, const std::string& file,
                   const char* what) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    const int error = errno;
    throw IoError(file, std::string("cannot ") + what + " (" + from + " -> " + to +
                            "): " + ErrnoText(error));
  }
}

}  // namespace

RunFolder::RunFolder(std::unique_ptr<State> state) : state_(std::move(state)) {}
RunFolder::RunFolder(RunFolder&&) noexcept = default;
RunFolder& RunFolder::operator=(RunFolder&&) noexcept = default;
RunFolder::~RunFolder() = default;

const std::string& RunFolder::staging() const { return state_->staging; }
const std::string& RunFolder::destination() const { return state_->destination; }
const std::string& RunFolder::previous() const { return state_->previous; }

RunFolder RunFolder::Begin(const std::string& destination, const RunFolderOptions& options) {
  if (destination.empty()) throw IoError("<empty path>", "no output folder given");
  // "run/" and "run" are the same folder: work on the path without trailing separators. A
  // path ending in "." or ".." (the working folder, say) is refused: the run replaces the
  // folder it names.
  fs::path raw(destination);
  while (!raw.has_filename() && raw.has_parent_path() && raw != raw.parent_path()) raw = raw.parent_path();
  fs::path dest = raw.lexically_normal();
  if (!dest.has_filename()) dest = dest.parent_path();
  const std::string name = dest.filename().string();
  const std::string last = raw.filename().string();
  if (name.empty() || name == "." || name == ".." || last == "." || last == "..") {
    throw IoError(destination, "the output folder must name a folder (not '.', '..' or '/')");
  }
  const fs::path parent = dest.parent_path().empty() ? fs::path(".") : dest.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) {
      throw IoError(destination, "cannot create the folder " + parent.string() + ": " +
                                     ec.message());
    }
  }

  auto state = std::make_unique<State>();
  state->destination = destination;
  state->parent = parent.string();
  state->options = options;

  // The lock, beside the destination (the destination itself is replaced by Commit()).
  const std::string lock_path = (parent / ("." + name + ".lock")).string();
  state->lock_fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (state->lock_fd < 0) {
    const int error = errno;
    throw IoError(destination, "cannot create the lock file " + lock_path + ": " + ErrnoText(error));
  }
  if (::flock(state->lock_fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error == EWOULDBLOCK) {
      throw IoError(destination, "another run holds the lock " + lock_path +
                                     " on this output folder; wait for it or choose another folder");
    }
    throw IoError(destination, "cannot lock " + lock_path + ": " + ErrnoText(error));
  }

  // Staging folders of runs that died (we hold the lock, so none is in use).
  const std::string staging_prefix = "." + name + ".staging-";
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(staging_prefix, 0) == 0) {
      std::error_code rm;
      fs::remove_all(e.path(), rm);
    }
  }

  // The destination: absent, empty, or a previous run.
  const fs::file_status st = fs::symlink_status(dest, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) {
      throw IoError(destination, "the output folder exists and is not a folder");
    }
    if (!IsEmptyFolder(dest)) {
      if (!options.keep_previous) {
        throw IoError(destination, "the output folder is not empty; choose a new or empty folder");
      }
      if (!options.marker_file.empty() && !fs::exists(dest / options.marker_file, ec)) {
        throw IoError(destination, "the output folder is not empty and holds no " +
                                       options.marker_file +
                                       ", so it is not a previous run; refusing to move it away "
                                       "(choose a new or empty folder)");
      }
    }
  }

  // A fresh, empty staging folder.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path s = parent / (staging_prefix + std::to_string(::getpid()) + "-" +
                                 std::to_string(counter++));
    if (fs::create_directory(s, ec)) {
      state->staging = s.string();
      break;
    }
    if (ec && ec != std::errc::file_exists) {
      throw IoError(destination, "cannot create the staging folder " + s.string() + ": " +
                                     ec.message());
    }
  }
  if (state->staging.empty()) throw IoError(destination, "cannot create a staging folder");
  return RunFolder(std::move(state));
}

void RunFolder::Commit() {
  State& s = *state_;
  if (s.committed) return;
  if (s.staging.empty()) throw IoError(s.destination, "the run folder was abandoned");
  fs::path dest = fs::path(s.destination).lexically_normal();
  if (!dest.has_filename()) dest = dest.parent_path();
  const std::string d = dest.string();
  const std::string prev = d + ".prev";
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(dest, ec));
  if (!exists) {
    RenameOrThrow(s.staging, d, s.destination, "move the run into place");
  } else if (IsEmptyFolder(dest)) {
    // An empty folder: rename() replaces an empty directory atomically.
    RenameOrThrow(s.staging, d, s.destination, "move the run into place");
  } else {
    fs::remove_all(prev, ec);  // the older previous run
    if (ec) throw IoError(s.destination, "cannot remove the older previous run " + prev + ": " + ec.message());
    // One atomic step: the new run at d, the previous one at the staging path.
    if (::renameat2(AT_FDCWD, s.staging.c_str(), AT_FDCWD, d.c_str(), RENAME_EXCHANGE) == 0) {
      const std::string old_run = s.staging;
      s.committed = true;  // the staging path now holds the previous run: keep it
      RenameOrThrow(old_run, prev, s.destination, "keep the previous run");
    } else {
      // No RENAME_EXCHANGE on this file system: two renames (a crash between them leaves the
      // previous run at .prev and the new one in the staging folder, both complete).
      RenameOrThrow(d, prev, s.destination, "keep the previous run");
      RenameOrThrow(s.staging, d, s.destination, "move the run into place");
    }
    s.previous = prev;
  }
  s.committed = true;
  SyncFolder(s.parent);
}

void RunFolder::Abandon() {
  State& s = *state_;
  if (s.committed || s.staging.empty()) return;
  std::error_code ec;
  fs::remove_all(s.staging, ec);
  s.staging.clear();
}

}  // namespace spot_io
