#include "spot_io/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "errno_text.h"

namespace spot_io {
using internal::ErrnoText;
namespace fs = std::filesystem;
namespace {

std::string FolderOf(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

std::string Mebibytes(std::size_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g MiB", static_cast<double>(bytes) / (1 << 20));
  return buffer;
}

// Writes all of bytes to fd; false with errno set on failure (a short write retries, so ENOSPC
// is reported).
bool WriteAll(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// mkstemp() next to path; the descriptor and the temporary name, or throws.
std::pair<int, std::string> MakeTemporary(const std::string& path) {
  std::string temp = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    const int error = errno;
    throw IoError(path, "cannot create a temporary file in the folder " + FolderOf(path) + ": " +
                            ErrnoText(error));
  }
  return {fd, temp};
}

}  // namespace

IoError::IoError(std::string file, std::string problem)
    : std::runtime_error(file + ": " + problem), file_(std::move(file)),
      problem_(std::move(problem)) {}

std::string ReadFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  if (path.empty()) throw IoError("<empty path>", "no " + what + " given");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw IoError(path, "cannot open " + what + ": " + ErrnoText(error));
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      ::close(fd);
      throw IoError(path, "cannot read " + what + ": it is a directory");
    }
    if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > max_bytes) {
      ::close(fd);
      throw IoError(path, what + " is " + Mebibytes(static_cast<std::size_t>(st.st_size)) +
                              ", more than the limit of " + Mebibytes(max_bytes));
    }
  }
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw IoError(path, "cannot read " + what + ": " + ErrnoText(error));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw IoError(path, what + " holds more than the limit of " + Mebibytes(max_bytes));
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  WriteFilesAtomically({{path, bytes}});
}

void WriteFilesAtomically(const std::vector<FileContents>& files) {
  std::vector<std::string> temps;  // temps[i] holds files[i] once written
  auto remove_temps = [&temps] {
    for (const std::string& t : temps) {
      if (!t.empty()) ::unlink(t.c_str());
    }
  };
  try {
    for (const FileContents& f : files) {
      const std::string& path = f.path;
      if (path.empty()) throw IoError("<empty path>", "no output file given");
      std::error_code ec;
      if (fs::is_directory(path, ec)) throw IoError(path, "cannot write: it is a directory");
      // Named, not a structured binding: C++17 lambdas cannot capture bindings (clang rejects it).
      const auto made = MakeTemporary(path);
      const int fd = made.first;
      const std::string temp = made.second;
      temps.push_back(temp);
      auto fail = [&, temp_name = temp](const std::string& step, int error) {
        ::close(fd);
        throw IoError(path, step + " " + temp_name + ": " + ErrnoText(error));
      };
      if (!WriteAll(fd, f.bytes)) fail("cannot write", errno);
      // mkstemp() creates the file 0600; the outputs are meant to be shared.
      if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) fail("cannot flush", errno);
      if (::close(fd) != 0) {
        const int error = errno;
        throw IoError(path, "cannot close " + temp + ": " + ErrnoText(error));
      }
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (std::rename(temps[i].c_str(), files[i].path.c_str()) != 0) {
        const int error = errno;
        throw IoError(files[i].path, "cannot rename " + temps[i] + ": " + ErrnoText(error));
      }
      temps[i].clear();  // in place: nothing to remove
    }
  } catch (...) {
    remove_temps();
    throw;
  }
  // Make the renames durable; best effort (the data is already in place).
  for (const FileContents& f : files) {
    const int dir_fd = ::open(FolderOf(f.path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd >= 0) {
      ::fsync(dir_fd);
      ::close(dir_fd);
    }
  }
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec) && !ec) return true;
  const fs::path pa = fs::absolute(a, ec).lexically_normal();
  const fs::path pb = fs::absolute(b, ec).lexically_normal();
  return !ec && pa == pb;
}

void CheckOutputs(const std::vector<FileArg>& outputs, const std::vector<FileArg>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const FileArg& out = outputs[i];
    if (out.path.empty()) throw IoError("<empty path>", out.option + ": no file name given");
    for (const FileArg& in : inputs) {
      if (!in.path.empty() && SameFile(out.path, in.path)) {
        throw IoError(out.path, out.option + " is the same file as the input " + in.option +
                                    " (it would be overwritten)");
      }
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (SameFile(out.path, outputs[k].path)) {
        throw IoError(out.path, out.option + " is the same file as " + outputs[k].option);
      }
    }
    std::error_code ec;
    if (fs::is_directory(out.path, ec)) {
      throw IoError(out.path, out.option + ": cannot write: it is a directory");
    }
    const std::string folder = FolderOf(out.path);
    const fs::file_status folder_status = fs::status(folder, ec);
    if (!fs::exists(folder_status)) {
      throw IoError(out.path, out.option + ": cannot write: the folder " + folder +
                                  " does not exist");
    }
    if (!fs::is_directory(folder_status)) {
      throw IoError(out.path, out.option + ": cannot write: " + folder + " is not a folder");
    }
    try {
      auto [fd, temp] = MakeTemporary(out.path);
      ::close(fd);
      ::unlink(temp.c_str());
    } catch (const IoError& e) {
      throw IoError(out.path, out.option + ": " + e.problem());
    }
  }
}

}  // namespace spot_io
