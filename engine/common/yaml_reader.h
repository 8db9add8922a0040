#pragma once
// One YAML reader for the engine's config files (robot, object, scene,
// sphere, job): typed getters whose errors all read
//   "<file>:<line>: <key>: <problem>"            (INVALID_ARGUMENT)
// ("<file>:<line>: <problem>" for problems of the document root, such as an
// unknown top-level key), with 1-based lines from YAML::Node::Mark(). `key`
// is the dotted path of the value in the file ("mount.xyz",
// "joint_weights.panda_joint1"); the line is that of the node itself, or of
// the map that lacks a required key.
//
// None of the getters throws; yaml-cpp parse errors become INVALID_ARGUMENT
// "<file>:<line>: malformed YAML: <reason>" in ParseYamlText/ParseYamlFile.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/common/file_access.h"

namespace automoma {

// ---- Limits of ParseYamlText ------------------------------------------------
// Inline YAML comes from clients: these bound what one document may cost
// before yaml-cpp (whose parser recurses once per nesting level) or any
// config reader sees it. Real configs are a few KB, < 10 levels deep and use
// a handful of anchors; each limit is far above that.

/// Largest YAML text accepted, in bytes.
inline constexpr size_t kMaxYamlBytes = size_t{8} << 20;  // 8 MiB
/// Deepest nesting of collections (maps and lists) accepted. yaml-cpp needs
/// about 0.5 KB of stack per level; 64 levels fit any thread's stack.
inline constexpr int kMaxYamlDepth = 64;
/// Most aliases (*name) in one document.
inline constexpr int kMaxYamlAliases = 10'000;
/// Most nodes of the document with every alias expanded. yaml-cpp shares an
/// aliased node, but readers that visit the tree see each use: nine levels
/// of nine aliases ("billion laughs") are 489 bytes and 9^9 nodes.
inline constexpr int64_t kMaxYamlExpandedNodes = 1'000'000;

/// OK when `text` is within the limits above; else INVALID_ARGUMENT
/// "<source>[:<line>]: YAML ... exceeds the limit of N (kMax...)". Linear in
/// the text and without recursion beyond kMaxYamlDepth: nesting is bounded
/// by a lexical scan before yaml-cpp's event parser counts nodes and aliases.
/// A text yaml-cpp cannot parse is OK here (ParseYamlText reports it).
absl::Status CheckYamlLimits(std::string_view text, std::string_view source);

/// Parses YAML text; `source` names it in messages. CheckYamlLimits first:
/// every YAML the engine and server read comes through here.
absl::StatusOr<YAML::Node> ParseYamlText(std::string_view text, std::string_view source);

/// Reads (through `files`, see file_access.h) and parses a YAML file; `what`
/// names its role ("robot config"). Errors: those of ReadFile, and
/// INVALID_ARGUMENT as ParseYamlText (`path` as written is the source).
absl::StatusOr<YAML::Node> ParseYamlFile(const std::filesystem::path& path, std::string_view what,
                                         const FileResolver* files = nullptr);

/// Typed getters over nodes of one document; every error names the source,
/// the node's line and the key (header comment).
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  /// 1-based line of `node`, 0 when unknown (an absent key).
  static int Line(const YAML::Node& node);
  /// "<source>:<line>", or "<source>" when the line is unknown.
  std::string Where(const YAML::Node& node) const;

  /// INVALID_ARGUMENT "<source>:<line>: <key>: <problem>" (no "<key>: " when key is empty).
  absl::Status Error(const YAML::Node& node, std::string_view key, std::string_view problem) const;
  /// `status` (same code) with its message prefixed by "<source>:<line>: <key>: ",
  /// for errors of files a value names (a referenced URDF, mesh, ...).
  absl::Status Annotate(const YAML::Node& node, std::string_view key,
                        const absl::Status& status) const;

  // ---- Structure ----------------------------------------------------------

  /// OK when `node` is a map; else "expected a map".
  absl::Status CheckMap(const YAML::Node& node, std::string_view key) const;
  /// OK when `node` is a sequence; else "expected a list".
  absl::Status CheckSequence(const YAML::Node& node, std::string_view key) const;
  /// CheckMap, and every key of `map` is in `allowed`; else, at the key's line,
  /// "unknown key 'K' (known: a, b, ...)".
  absl::Status CheckKeys(const YAML::Node& map, std::string_view key,
                         const std::set<std::string>& allowed) const;
  /// map[name]; "missing required key '<name>'" at the map's line when absent.
  /// `key` is the map's own path ("" for the root).
  absl::StatusOr<YAML::Node> Required(const YAML::Node& map, std::string_view key,
                                      const std::string& name) const;
  /// `key` + "." + `name`, or `name` when key is empty.
  static std::string Join(std::string_view key, std::string_view name);

  // ---- Scalars ------------------------------------------------------------

  /// Any scalar, the empty string included; else "expected a string".
  absl::StatusOr<std::string> String(const YAML::Node& node, std::string_view key) const;
  /// A non-empty scalar; else "expected a non-empty string".
  absl::StatusOr<std::string> NonEmptyString(const YAML::Node& node, std::string_view key) const;
  /// A finite number; else "expected a number" (not a scalar) or
  /// "expected a finite number, got '<text>'".
  absl::StatusOr<double> Double(const YAML::Node& node, std::string_view key) const;
  /// Double and > 0; else "must be > 0, got <text>".
  absl::StatusOr<double> Positive(const YAML::Node& node, std::string_view key) const;
  /// A decimal integer (no fraction); else "expected an integer, got '<text>'".
  absl::StatusOr<int> Int(const YAML::Node& node, std::string_view key) const;
  /// Int and >= 1; else "must be an integer >= 1, got '<text>'".
  absl::StatusOr<int> PositiveInt(const YAML::Node& node, std::string_view key) const;
  /// An unsigned 64-bit decimal; else "expected an unsigned 64-bit integer, got '<text>'".
  absl::StatusOr<uint64_t> Uint64(const YAML::Node& node, std::string_view key) const;
  /// The literals true / false; with `yaml11_spellings` also yaml-cpp's
  /// y/yes/on/n/no/off forms. Else "expected true or false".
  absl::StatusOr<bool> Bool(const YAML::Node& node, std::string_view key,
                            bool yaml11_spellings = false) const;

  // ---- Lists, maps, poses ---------------------------------------------------

  /// A list of finite numbers, of `size` entries when size >= 0; else
  /// "expected a list of numbers" / "expected N numbers, found M" / Double's.
  absl::StatusOr<std::vector<double>> Doubles(const YAML::Node& node, std::string_view key,
                                              int size = -1) const;
  /// Doubles(node, key, 3).
  absl::StatusOr<Eigen::Vector3d> Vector3(const YAML::Node& node, std::string_view key) const;
  /// [lower, upper] with lower <= upper; else Doubles' errors or "lower L > upper U".
  absl::StatusOr<std::pair<double, double>> Range(const YAML::Node& node,
                                                  std::string_view key) const;
  /// {name: number, ...} (null = empty); else "expected a map of name to number"
  /// or Double's error at "<key>.<name>".
  absl::StatusOr<std::map<std::string, double>> DoubleMap(const YAML::Node& node,
                                                          std::string_view key) const;
  /// The optional `xyz` (m) and `rpy` (rad, URDF R = Rz(y) Ry(p) Rx(r)) of
  /// `map` as a pose; absent entries are 0. Errors as Vector3 at "<key>.xyz" / "<key>.rpy".
  absl::StatusOr<Eigen::Isometry3d> XyzRpyPose(const YAML::Node& map, std::string_view key) const;

 private:
  std::string source_;
};

}  // namespace automoma
