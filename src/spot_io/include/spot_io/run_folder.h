#pragma once
/// @file
/// A run's output folder as one unit (issue 15): the files of a run are written into a fresh
/// staging folder beside the destination and the whole folder is moved into place at the end,
/// under a lock against a second run on the same destination. After a crash or kill -9 the
/// destination still holds the previous run, complete; two runs never mix their files.

#include <memory>
#include <string>

#include "spot_io/file.h"

namespace spot_io {

/// What Begin() does when the destination folder exists and is not empty.
struct RunFolderOptions {
  /// The file that marks a folder as a previous run of the same program (default
  /// "summary.json", which every run writes). A non-empty destination without it is not a run:
  /// Begin() refuses it (exit 2 in the CLIs), so that a mistyped --out never moves a user's
  /// folder away.
  std::string marker_file = "summary.json";
  /// true (default): a previous run in the destination is kept as "<destination>.prev" (an older
  /// .prev is deleted) when the new run is committed. false: Begin() refuses a non-empty
  /// destination.
  bool keep_previous = true;
};

/// The folder a run writes into, and its commit.
///
/// Begin(destination):
///  - takes the lock "<parent>/.<name>.lock" (flock, not waiting): a second run on the same
///    destination is refused with IoError ("... another run holds the lock ...") while the
///    first runs; the lock ends with the process, kill -9 included (the lock file stays, empty);
///  - removes staging folders of earlier runs that died ("<parent>/.<name>.staging-*");
///  - checks the destination: absent, an empty folder, or a previous run (has marker_file);
///    anything else (a file, a folder of other things) is refused with IoError;
///  - creates the empty staging folder "<parent>/.<name>.staging-<pid>-<n>".
/// The run writes its files into staging(). Commit() then moves the staging folder to the
/// destination: with renameat2(RENAME_EXCHANGE) where the file system has it (one atomic
/// step), else two renames; a previous run becomes "<destination>.prev" (an empty destination
/// folder is simply replaced). A RunFolder destroyed
/// without Commit() removes its staging folder (the destination is untouched).
class RunFolder {
 public:
  /// @throws IoError (file = destination) if the lock is held, the destination is refused, or
  ///   a folder cannot be created.
  [[nodiscard]] static RunFolder Begin(const std::string& destination,
                                       const RunFolderOptions& options = {});

  RunFolder(RunFolder&&) noexcept;
  RunFolder& operator=(RunFolder&&) noexcept;
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  /// Removes the staging folder unless committed; releases the lock.
  ~RunFolder();

  /// The folder to write the run's files into (exists, empty at Begin()).
  [[nodiscard]] const std::string& staging() const;
  /// The destination given to Begin().
  [[nodiscard]] const std::string& destination() const;
  /// Where the previous run went, once Commit() kept one; empty otherwise.
  [[nodiscard]] const std::string& previous() const;

  /// Moves the staging folder into place (see the class comment) and syncs the parent folder.
  /// @throws IoError (file = destination) if a rename fails; then the destination is as it was
  ///   and the staging folder is left for inspection (removed by the next Begin()).
  void Commit();

  /// Removes the staging folder now (the destination is untouched). Idempotent.
  void Abandon();

 private:
  struct State;
  explicit RunFolder(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace spot_io
