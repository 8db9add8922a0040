#include "engine/common/file_access.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "absl/strings/str_cat.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

// Debian's Abseil has its own string_view, which StrCat needs.
absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Component-wise prefix test on canonical paths ("/a/bc" is not inside "/a/b").
bool IsInside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

absl::Status CannotRead(std::string_view what, const fs::path& path, int error) {
  return absl::NotFoundError(
      absl::StrCat("cannot read ", Sv(what), " '", path.string(), "': ", std::strerror(error)));
}

}  // namespace

absl::StatusOr<fs::path> AllowAllFileResolver::Resolve(const fs::path& path,
                                                       std::string_view what) const {
  if (path.empty()) return absl::InvalidArgumentError(absl::StrCat("empty ", Sv(what), " path"));
  return path;
}

const FileResolver& DefaultFileResolver() {
  static const AllowAllFileResolver kResolver;
  return kResolver;
}

RootedFileResolver::RootedFileResolver(std::vector<std::string> roots) {
  for (const std::string& root : roots) {
    std::error_code ec;
    fs::path canonical = fs::canonical(root, ec);
    if (!ec) roots_.push_back(std::move(canonical));
  }
}

absl::StatusOr<fs::path> RootedFileResolver::Resolve(const fs::path& path,
                                                     std::string_view what) const {
  if (path.empty()) return absl::InvalidArgumentError(absl::StrCat("empty ", Sv(what), " path"));
  if (roots_.empty()) {
    return absl::PermissionDeniedError(absl::StrCat(
        Sv(what), " '", path.string(), "' refused: no allowed asset roots are configured"));
  }
  // One answer for every path outside the roots, whether it exists, is
  // unreadable or is a symlink's target: no existence oracle, and the
  // server's own paths outside the roots are never named.
  const auto outside = [&] {
    return absl::PermissionDeniedError(
        absl::StrCat(Sv(what), " '", path.string(), "' is outside the allowed asset roots"));
  };
  const auto within_roots = [&](const fs::path& p) {
    for (const fs::path& root : roots_) {
      if (IsInside(p, root)) return true;
    }
    return false;
  };
  std::error_code ec;
  // weakly_canonical follows the symlinks of the existing prefix and folds
  // "..", so a symlink or "../" escape is judged by where it really points.
  const fs::path absolute = fs::absolute(path, ec);
  const fs::path resolved = ec ? fs::path() : fs::weakly_canonical(absolute, ec);
  if (ec) {
    if (!within_roots(absolute.lexically_normal())) return outside();
    return absl::InvalidArgumentError(
        absl::StrCat("cannot resolve ", Sv(what), " '", path.string(), "': ", ec.message()));
  }
  if (!within_roots(resolved)) return outside();
  if (!fs::exists(resolved, ec)) {
    // A dangling symlink is left unresolved by weakly_canonical: judge it by
    // its target, or a planted link would tell whether an outside file exists.
    fs::path link = resolved;
    for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(link, ec)); ++hops) {
      const fs::path target = fs::read_symlink(link, ec);
      if (ec) break;
      link = (target.is_absolute() ? target : link.parent_path() / target).lexically_normal();
      if (!within_roots(link)) return outside();
    }
    return absl::NotFoundError(absl::StrCat(Sv(what), " '", path.string(), "' does not exist"));
  }
  return resolved;
}

absl::StatusOr<fs::path> ResolveFile(const FileResolver* files, const fs::path& path,
                                     std::string_view what) {
  if (files == nullptr) return path;
  return files->Resolve(path, what);
}

absl::StatusOr<std::string> ReadFile(const fs::path& path, std::string_view what,
                                     const FileResolver* files) {
  absl::StatusOr<fs::path> resolved = ResolveFile(files, path, what);
  if (!resolved.ok()) return resolved.status();
  std::error_code ec;
  // fopen() of a directory succeeds on Linux; say what is wrong instead.
  if (fs::is_directory(*resolved, ec)) return CannotRead(what, *resolved, EISDIR);
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(resolved->c_str(), "rb"),
                                                       &std::fclose);
  if (!file) return CannotRead(what, *resolved, errno != 0 ? errno : ENOENT);
  std::string text;
  char buffer[1 << 16];
  for (size_t n; (n = std::fread(buffer, 1, sizeof(buffer), file.get())) > 0;)
    text.append(buffer, n);
  if (std::ferror(file.get())) return CannotRead(what, *resolved, errno != 0 ? errno : EIO);
  return text;
}

}  // namespace automoma
