#include "engine/dataset/output_dir.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/sha256.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

constexpr char kTempMarker[] = ".tmp-";
constexpr char kProbePrefix[] = ".write-probe-";

std::string ErrnoText(int error) { return std::strerror(error); }

// A name inside the folder: one component, not "." or "..".
absl::Status CheckName(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", name, "' is not a file name inside the output folder"));
  }
  return absl::OkStatus();
}

// "<pid>-<seq>-<random>": unique per process, call and attempt, and not
// guessable, so a link planted under a predicted name never meets O_EXCL.
std::string UniqueSuffix() {
  static std::atomic<uint64_t> sequence{0};
  uint64_t random = 0;
  if (::getrandom(&random, sizeof(random), GRND_NONBLOCK) != sizeof(random)) {
    random = static_cast<uint64_t>(
                 std::chrono::high_resolution_clock::now().time_since_epoch().count()) *
             0x9E3779B97F4A7C15ull;
  }
  return absl::StrFormat("%d-%d-%016x", ::getpid(), sequence.fetch_add(1), random);
}

// What lies at `name` in `dir_fd`, never following a link.
enum class Kind { kMissing, kRegular, kDirectory, kLink, kOther };
Kind KindAt(int dir_fd, const std::string& name) {
  struct stat st;
  if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return Kind::kMissing;
  if (S_ISLNK(st.st_mode)) return Kind::kLink;
  if (S_ISREG(st.st_mode)) return Kind::kRegular;
  if (S_ISDIR(st.st_mode)) return Kind::kDirectory;
  return Kind::kOther;
}

absl::Status RefuseKind(Kind kind, const std::string& where) {
  if (kind == Kind::kLink) {
    return absl::FailedPreconditionError(absl::StrCat(
        "'", where, "' is a symbolic link; the output folder must not hold links (refused)"));
  }
  return absl::FailedPreconditionError(absl::StrCat("'", where, "' is not a regular file"));
}

// The folder an fd refers to, by the kernel's name for it ("" if unknown).
std::string FdPath(int fd) {
  std::array<char, 4096> buffer{};
  const std::string link = absl::StrCat("/proc/self/fd/", fd);
  const ssize_t n = ::readlink(link.c_str(), buffer.data(), buffer.size() - 1);
  if (n <= 0) return "";
  return std::string(buffer.data(), static_cast<size_t>(n));
}

}  // namespace

absl::StatusOr<OutputDir> OutputDir::Open(const std::string& path, bool create,
                                          const FileResolver* files) {
  if (path.empty()) return absl::InvalidArgumentError("the output folder path is empty");
  fs::path p = fs::absolute(path).lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  // The existing ancestor (the caller's part, links followed) and the
  // components below it, down to the output folder itself.
  fs::path ancestor = p.has_filename() ? p.parent_path() : p;
  std::vector<std::string> below;
  if (p.has_filename()) below.push_back(p.filename().string());
  std::error_code ec;
  while (!fs::is_directory(ancestor, ec) && ancestor.has_relative_path()) {
    below.insert(below.begin(), ancestor.filename().string());
    ancestor = ancestor.parent_path();
  }
  if (!create && below.size() > 1) {
    return absl::NotFoundError(absl::StrCat("output folder '", p.string(), "' does not exist"));
  }
  int fd = ::open(ancestor.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return absl::FailedPreconditionError(absl::StrCat("output folder '", p.string(),
                                                      "' cannot be opened: '", ancestor.string(),
                                                      "': ", ErrnoText(errno)));
  }
  OutputDir dir(fd, p.string());
  if (files != nullptr) {
    // The folder that was opened, not the one the path names now.
    const std::string opened = FdPath(fd);
    auto inside = files->Resolve(opened.empty() ? ancestor : fs::path(opened), "output folder");
    if (!inside.ok()) {
      // The resolver's message would name where the folder really is: a
      // server path outside the roots, which a request must not learn.
      return absl::Status(inside.status().code(),
                          absl::StrCat("output folder '", p.string(),
                                       "' is outside the allowed asset roots (or cannot be "
                                       "checked against them)"));
    }
  }
  fs::path at = ancestor;
  for (const std::string& component : below) {
    at /= component;
    if (create && ::mkdirat(dir.fd_, component.c_str(), 0755) != 0 && errno != EEXIST) {
      return absl::FailedPreconditionError(absl::StrCat("output folder '", p.string(),
                                                        "' cannot be created: '", at.string(),
                                                        "': ", ErrnoText(errno)));
    }
    const int next =
        ::openat(dir.fd_, component.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (next < 0) {
      const int error = errno;
      const Kind kind = KindAt(dir.fd_, component);
      if (kind == Kind::kMissing) {
        return absl::NotFoundError(absl::StrCat("output folder '", p.string(), "' does not exist"));
      }
      if (kind == Kind::kLink) {
        return absl::FailedPreconditionError(
            absl::StrCat("output folder '", p.string(), "': '", at.string(),
                         "' is a symbolic link; the output folder must not be or pass through "
                         "a link it creates (refused)"));
      }
      return absl::FailedPreconditionError(
          absl::StrCat("output folder '", p.string(), "' cannot be created: '", at.string(),
                       "' is not a directory (", ErrnoText(error), ")"));
    }
    ::close(dir.fd_);
    dir.fd_ = next;
  }
  return dir;
}

OutputDir::OutputDir(OutputDir&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

OutputDir& OutputDir::operator=(OutputDir&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

OutputDir::~OutputDir() {
  if (fd_ >= 0) ::close(fd_);
}

std::string OutputDir::PathOf(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

absl::StatusOr<OutputDir> OutputDir::Reopen() const {
  const int fd = ::openat(fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("output folder '", path_, "' cannot be reopened: ", ErrnoText(errno)));
  }
  return OutputDir(fd, path_);
}

absl::Status OutputDir::LockExclusive() {
  int rc;
  do {
    rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc == 0) return absl::OkStatus();
  if (errno == EWOULDBLOCK) {
    return absl::FailedPreconditionError(absl::StrCat(
        "output folder '", path_,
        "' is in use by another job (a GenerateDataset call or an automoma generate process "
        "holds its lock); wait for it or choose another folder"));
  }
  return absl::FailedPreconditionError(
      absl::StrCat("output folder '", path_, "' cannot be locked: ", ErrnoText(errno)));
}

absl::StatusOr<std::pair<int, std::string>> OutputDir::CreateTemporary(
    const std::string& name) const {
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::string tmp = absl::StrCat(name, kTempMarker, UniqueSuffix());
    const int fd =
        ::openat(fd_, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return std::make_pair(fd, std::move(tmp));
    if (errno != EEXIST) {
      return absl::InternalError(
          absl::StrCat("cannot create '", PathOf(tmp), "': ", ErrnoText(errno)));
    }
  }
  return absl::InternalError(
      absl::StrCat("cannot create a temporary for '", PathOf(name), "': every name was taken"));
}

absl::Status OutputDir::ProbeWritable() const {
  const std::string probe = absl::StrCat(kProbePrefix, UniqueSuffix());
  const int fd =
      ::openat(fd_, probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("output directory '", path_, "' is not writable: ", ErrnoText(errno)));
  }
  const bool wrote = ::write(fd, "probe", 5) == 5;
  ::close(fd);
  ::unlinkat(fd_, probe.c_str(), 0);
  if (!wrote) {
    return absl::FailedPreconditionError(
        absl::StrCat("output directory '", path_, "' is not writable"));
  }
  return absl::OkStatus();
}

absl::Status OutputDir::WriteAtomically(const std::string& name, std::string_view contents) const {
  if (auto status = CheckName(name); !status.ok()) return status;
  auto created = CreateTemporary(name);
  if (!created.ok()) return created.status();
  // Not a structured binding: clang 14 (the fuzz build) cannot capture one.
  const int fd = created->first;
  const std::string tmp = std::move(created->second);
  auto fail = [&](const std::string& what) {
    const absl::Status status =
        absl::InternalError(absl::StrCat(what, " '", PathOf(tmp), "': ", ErrnoText(errno)));
    ::unlinkat(fd_, tmp.c_str(), 0);
    return status;
  };
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return fail("cannot write");
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    return fail("fsync failed of");
  }
  if (::close(fd) != 0) return fail("cannot close");
  if (::renameat(fd_, tmp.c_str(), fd_, name.c_str()) != 0) {
    return fail(absl::StrCat("cannot rename to '", name, "'"));
  }
  ::fsync(fd_);
  return absl::OkStatus();
}

absl::StatusOr<bool> OutputDir::HasRegularFile(const std::string& name) const {
  if (auto status = CheckName(name); !status.ok()) return status;
  const Kind kind = KindAt(fd_, name);
  if (kind == Kind::kMissing) return false;
  if (kind == Kind::kRegular) return true;
  return RefuseKind(kind, PathOf(name));
}

absl::StatusOr<int> OutputDir::OpenRegular(const std::string& name) const {
  if (auto status = CheckName(name); !status.ok()) return status;
  const int fd = ::openat(fd_, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    const Kind kind = KindAt(fd_, name);
    if (kind == Kind::kMissing) {
      return absl::NotFoundError(absl::StrCat("'", PathOf(name), "' does not exist"));
    }
    if (kind != Kind::kRegular) return RefuseKind(kind, PathOf(name));
    return absl::FailedPreconditionError(
        absl::StrCat("cannot open '", PathOf(name), "': ", ErrnoText(error)));
  }
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return RefuseKind(Kind::kOther, PathOf(name));
  }
  return fd;
}

// Reads `fd` to its end in 64 KiB chunks, handing each to `consume` (which
// may stop the read with an error), and closes it.
absl::Status OutputDir::ReadChunks(
    int fd, const std::string& name,
    const std::function<absl::Status(const char*, size_t)>& consume) const {
  std::array<char, 1 << 16> buffer;
  absl::Status status;
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      status = absl::FailedPreconditionError(
          absl::StrCat("cannot read '", PathOf(name), "': ", ErrnoText(errno)));
      break;
    }
    if (n == 0) break;
    status = consume(buffer.data(), static_cast<size_t>(n));
    if (!status.ok()) break;
  }
  ::close(fd);
  return status;
}

absl::StatusOr<std::string> OutputDir::ReadFile(const std::string& name, uint64_t max_bytes) const {
  auto fd = OpenRegular(name);
  if (!fd.ok()) return fd.status();
  struct stat st;
  if (::fstat(*fd, &st) == 0 && static_cast<uint64_t>(st.st_size) > max_bytes) {
    ::close(*fd);
    return absl::FailedPreconditionError(absl::StrCat(
        "'", PathOf(name), "' is ", st.st_size, " bytes, more than the ", max_bytes, " allowed"));
  }
  std::string text;
  const absl::Status read = ReadChunks(*fd, name, [&](const char* data, size_t n) {
    if (text.size() + n > max_bytes) {
      return absl::FailedPreconditionError(
          absl::StrCat("'", PathOf(name), "' is more than the ", max_bytes, " bytes allowed"));
    }
    text.append(data, n);
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  return text;
}

absl::StatusOr<std::string> OutputDir::HashFile(const std::string& name) const {
  auto fd = OpenRegular(name);
  if (!fd.ok()) return fd.status();
  Sha256 hash;
  const absl::Status read = ReadChunks(*fd, name, [&](const char* data, size_t n) {
    hash.Update(data, n);
    return absl::OkStatus();
  });
  if (!read.ok()) return read;
  return hash.HexDigest();
}

absl::StatusOr<std::vector<std::string>> OutputDir::List() const {
  // A description of its own: readdir moves the offset, and fd_ stays ours.
  const int fd = ::openat(fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  DIR* d = fd >= 0 ? ::fdopendir(fd) : nullptr;
  if (d == nullptr) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    return absl::InternalError(
        absl::StrCat("cannot list output folder '", path_, "': ", ErrnoText(error)));
  }
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(d)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(d);
  return names;
}

int OutputDir::RemoveStrayTemporaries() const {
  auto names = List();
  if (!names.ok()) return 0;
  int removed = 0;
  for (const std::string& name : *names) {
    if (!IsTemporaryName(name) || KindAt(fd_, name) != Kind::kRegular) continue;
    // unlinkat never follows: a link swapped in meanwhile is what goes.
    if (::unlinkat(fd_, name.c_str(), 0) == 0) ++removed;
  }
  return removed;
}

bool OutputDir::IsTemporaryName(std::string_view name) {
  return name.find(kTempMarker) != std::string_view::npos || name.rfind(kProbePrefix, 0) == 0;
}

}  // namespace automoma
