#include "atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "terrain_io/terrain_error.h"

namespace terrain_io::internal {
namespace {

std::string ErrnoText(int error) { return std::strerror(error); }

// Writes all of text to fd.
bool WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  // mkstemp() in the target's directory, so that rename() is atomic (same file system).
  std::string temp = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    throw TerrainError(path, "", "cannot create a temporary file next to it: " +
                                     ErrnoText(errno));
  }
  auto fail = [&](const std::string& what, int error) {
    ::unlink(temp.c_str());
    throw TerrainError(path, "", what + ": " + ErrnoText(error));
  };
  if (!WriteAll(fd, bytes)) {
    const int error = errno;
    ::close(fd);
    fail("cannot write " + temp, error);
  }
  // mkstemp() creates the file 0600; the files are meant to be shared.
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail("cannot flush " + temp, error);
  }
  if (::close(fd) != 0) fail("cannot close " + temp, errno);
  if (std::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename " + temp, errno);
  // Make the rename durable; best effort.
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw TerrainError(path, "", "cannot read " + what + ": it is a directory");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw TerrainError(path, "", "cannot open " + what + ": " + ErrnoText(errno));
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw TerrainError(path, "", "cannot read " + what + ": " + ErrnoText(error));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace terrain_io::internal
