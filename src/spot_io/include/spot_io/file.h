#pragma once
/// @file
/// The workspace's one file writer and reader (issue 15). Every CLI writes its outputs with
/// WriteFileAtomically(), checks them with CheckOutputs() before any work starts, and reads its
/// inputs with ReadFile() under a size limit.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace spot_io {

/// A file that cannot be read or written. what() is "<file>: <problem>".
class IoError : public std::runtime_error {
 public:
  IoError(std::string file, std::string problem);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

/// The default size limit of ReadFile(): 64 MiB. A terrain of 10^5 stones is about 10 MB; a
/// larger input is refused instead of read until memory runs out (/dev/zero).
inline constexpr std::size_t kDefaultMaxInputBytes = std::size_t{64} << 20;

/// Reads the whole file (regular files, pipes and devices alike) but never more than max_bytes.
/// @param what  the kind of file, for messages ("cannot open terrain file: No such file ...").
/// @throws IoError (file = path) if path is a directory, cannot be opened or read, or holds more
///   than max_bytes bytes (the message gives the limit).
[[nodiscard]] std::string ReadFile(const std::string& path, const std::string& what,
                                   std::size_t max_bytes = kDefaultMaxInputBytes);

/// Writes bytes to path atomically: they go to a temporary file "path.tmp-XXXXXX" in the same
/// folder (so that the rename is atomic), every write() checked, made 0644, fsync'ed, closed
/// (checked) and renamed over path; then the folder is fsync'ed (best effort). On any failure
/// (full disk included) the temporary file is removed and path is left as it was: absent or
/// with its old contents, never partial.
/// @throws IoError (file = path) naming the failed step and the errno text.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

/// A file to write and its contents.
struct FileContents {
  std::string path;
  std::string_view bytes;
};

/// Writes several files as one unit, as far as the file system allows: every file goes to its
/// temporary file first (checked writes, fsync); only when all of them are written are they
/// renamed into place. A failed write (full disk) renames nothing and removes every temporary,
/// so all old files stay as they were.
/// @throws IoError (file = the failing path).
void WriteFilesAtomically(const std::vector<FileContents>& files);

/// One output of a command: its option (for messages, e.g. "--out") and its path.
struct FileArg {
  std::string option;
  std::string path;
};

/// Checks, before any work, that every output can be written and destroys no input:
///  - the path is not empty and not an existing directory;
///  - its folder exists and a file can be created in it (a temporary file is created there and
///    removed again);
///  - it is not the same file as any input (same path or hard/soft link to it) nor as another
///    output.
/// Inputs that do not exist are ignored here (their reader reports them).
/// @throws IoError (file = the output's path) whose problem names the option.
void CheckOutputs(const std::vector<FileArg>& outputs, const std::vector<FileArg>& inputs = {});

/// True if a and b name the same existing file, or the same path once made absolute and
/// normalized.
[[nodiscard]] bool SameFile(const std::string& a, const std::string& b);

}  // namespace spot_io
