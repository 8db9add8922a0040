#pragma once
// The output folder of a dataset job, held open as a directory descriptor.
//
// Why: the folder is checked once (asset roots, writability) and then written
// for hours; every path-based open after the check could be redirected by a
// symlink planted in the folder or by swapping the folder (or a parent) for a
// symlink. So the folder is opened once, O_NOFOLLOW for every component this
// class creates and for the folder itself, and every file operation of the
// job is relative to that descriptor (openat, renameat, unlinkat, fstatat):
//   - writes go to a fresh temporary created O_CREAT | O_EXCL | O_NOFOLLOW
//     ("<name>.tmp-<pid>-<seq>-<random>", unique per process, call and
//     attempt), fsync'ed, renamed over <name> with renameat (which replaces
//     a planted link <name> instead of following it) and the folder fsync'ed;
//   - reads refuse links and anything but regular files (FailedPrecondition
//     naming the file; never its contents), opened O_NONBLOCK so a planted
//     FIFO cannot hang the job;
//   - an exclusive flock on the descriptor (LockExclusive) keeps a second job
//     (another GenerateDataset call, another `automoma generate` process) out
//     of the folder while a job runs.
// The part of the path that already exists above the output folder is the
// caller's and is opened as given (symlinks there are allowed); with a
// FileResolver the folder that was actually opened is checked against it
// (through /proc/self/fd), so a parent swapped after the caller's check is
// refused rather than written.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"

namespace automoma {

class OutputDir {
 public:
  /// Opens the folder `path`, creating it (and missing parents, each opened
  /// O_NOFOLLOW) when `create`. With `files` (non-null) the opened folder's
  /// real location must pass the resolver. Errors: FailedPrecondition naming
  /// the component when it is a symbolic link or not a folder, or when it
  /// cannot be created; NotFound when it is missing and !create; the
  /// resolver's status (PermissionDenied) prefixed with the folder.
  static absl::StatusOr<OutputDir> Open(const std::string& path, bool create,
                                        const FileResolver* files = nullptr);

  OutputDir(OutputDir&& other) noexcept;
  OutputDir& operator=(OutputDir&& other) noexcept;
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  ~OutputDir();

  /// The path it was opened by (for messages and summaries only; never
  /// opened again).
  const std::string& path() const { return path_; }
  /// "<path>/<name>", for messages.
  std::string PathOf(const std::string& name) const;

  /// The same folder under a new open file description (its own flock),
  /// without going through the path again.
  absl::StatusOr<OutputDir> Reopen() const;

  /// Takes the job lock (flock LOCK_EX | LOCK_NB), released when this object
  /// is destroyed. FailedPrecondition "output folder '<path>' is in use by
  /// another job" when another descriptor holds it.
  absl::Status LockExclusive();

  /// Creates, writes and removes a uniquely named probe file: access() says
  /// yes to root for everything. FailedPrecondition when it cannot.
  absl::Status ProbeWritable() const;

  /// Writes `contents` to `name` atomically (see the header comment).
  /// InvalidArgument for a name that is not one path component; Internal on
  /// filesystem errors.
  absl::Status WriteAtomically(const std::string& name, std::string_view contents) const;

  /// Whether `name` exists as a regular file (false when missing).
  /// FailedPrecondition when it is a symbolic link or not a regular file.
  absl::StatusOr<bool> HasRegularFile(const std::string& name) const;

  /// The whole regular file `name`. NotFound when missing; FailedPrecondition
  /// when a link, not a regular file, or larger than max_bytes.
  absl::StatusOr<std::string> ReadFile(const std::string& name, uint64_t max_bytes) const;

  /// SHA-256 (hex) of the regular file `name`; errors as ReadFile.
  absl::StatusOr<std::string> HashFile(const std::string& name) const;

  /// Names in the folder (not "." and ".."), unsorted.
  absl::StatusOr<std::vector<std::string>> List() const;

  /// Removes every regular file whose name IsTemporaryName (leftovers of a
  /// killed run; only call while holding the lock). Links and folders are
  /// left alone and nothing is followed. Returns how many were removed.
  int RemoveStrayTemporaries() const;

  /// Names this class gives its temporaries and probes.
  static bool IsTemporaryName(std::string_view name);

 private:
  OutputDir(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}

  // Creates a fresh temporary for `name` (O_EXCL); returns its fd and name.
  absl::StatusOr<std::pair<int, std::string>> CreateTemporary(const std::string& name) const;
  absl::Status ReadChunks(int fd, const std::string& name,
                          const std::function<absl::Status(const char*, size_t)>& consume) const;
  // Opens `name` for reading: a regular file, never through a link.
  absl::StatusOr<int> OpenRegular(const std::string& name) const;

  int fd_ = -1;
  std::string path_;
};

}  // namespace automoma
