#include "engine/common/yaml_reader.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/pose.h"
#include "engine/common/status_macros.h"

namespace automoma {
namespace {

// Debian's Abseil has its own string_view, which StrCat needs.
absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Absent keys of a const map are "zombie" nodes whose type queries throw;
// these treat them as "not that type".
bool Is(const YAML::Node& node, YAML::NodeType::value type) {
  return node.IsDefined() && node.Type() == type;
}
bool IsScalar(const YAML::Node& node) { return Is(node, YAML::NodeType::Scalar); }
bool IsSequence(const YAML::Node& node) { return Is(node, YAML::NodeType::Sequence); }
bool IsMap(const YAML::Node& node) { return Is(node, YAML::NodeType::Map); }

}  // namespace

absl::StatusOr<YAML::Node> ParseYamlText(std::string_view text, std::string_view source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(Sv(source), ":", e.mark.line + 1, ": malformed YAML: ", e.msg));
  }
}

absl::StatusOr<YAML::Node> ParseYamlFile(const std::filesystem::path& path, std::string_view what,
                                         const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::filesystem::path resolved, ResolveFile(files, path, what));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, what));
  return ParseYamlText(text, path.string());
}

int YamlReader::Line(const YAML::Node& node) {
  try {
    if (!node.IsDefined()) return 0;
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? mark.line + 1 : 0;
  } catch (const YAML::Exception&) {
    return 0;  // an invalid (zombie) node has no mark
  }
}

std::string YamlReader::Where(const YAML::Node& node) const {
  const int line = Line(node);
  return line > 0 ? absl::StrCat(source_, ":", line) : source_;
}

absl::Status YamlReader::Error(const YAML::Node& node, std::string_view key,
                               std::string_view problem) const {
  return absl::InvalidArgumentError(
      absl::StrCat(Where(node), ": ", Sv(key), key.empty() ? "" : ": ", Sv(problem)));
}

absl::Status YamlReader::Annotate(const YAML::Node& node, std::string_view key,
                                  const absl::Status& status) const {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(Where(node), ": ", Sv(key),
                                                  key.empty() ? "" : ": ", status.message()));
}

absl::Status YamlReader::CheckMap(const YAML::Node& node, std::string_view key) const {
  return IsMap(node) ? absl::OkStatus() : Error(node, key, "expected a map");
}

absl::Status YamlReader::CheckSequence(const YAML::Node& node, std::string_view key) const {
  return IsSequence(node) ? absl::OkStatus() : Error(node, key, "expected a list");
}

absl::Status YamlReader::CheckKeys(const YAML::Node& map, std::string_view key,
                                   const std::set<std::string>& allowed) const {
  AUTOMOMA_RETURN_IF_ERROR(CheckMap(map, key));
  for (const auto& kv : map) {
    const std::string name = IsScalar(kv.first) ? kv.first.Scalar() : "?";
    if (!allowed.contains(name)) {
      return Error(
          kv.first, key,
          absl::StrCat("unknown key '", name, "' (known: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<YAML::Node> YamlReader::Required(const YAML::Node& map, std::string_view key,
                                                const std::string& name) const {
  if (IsMap(map)) {
    if (const YAML::Node value = map[name]) return value;
  }
  return Error(map, key, absl::StrCat("missing required key '", name, "'"));
}

std::string YamlReader::Join(std::string_view key, std::string_view name) {
  return key.empty() ? std::string(name) : absl::StrCat(Sv(key), ".", Sv(name));
}

absl::StatusOr<std::string> YamlReader::String(const YAML::Node& node, std::string_view key) const {
  if (!IsScalar(node)) return Error(node, key, "expected a string");
  return node.Scalar();
}

absl::StatusOr<std::string> YamlReader::NonEmptyString(const YAML::Node& node,
                                                       std::string_view key) const {
  if (!IsScalar(node) || node.Scalar().empty())
    return Error(node, key, "expected a non-empty string");
  return node.Scalar();
}

absl::StatusOr<double> YamlReader::Double(const YAML::Node& node, std::string_view key) const {
  if (!IsScalar(node)) return Error(node, key, "expected a number");
  double v = 0;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    return Error(node, key, absl::StrCat("expected a finite number, got '", node.Scalar(), "'"));
  }
  return v;
}

absl::StatusOr<double> YamlReader::Positive(const YAML::Node& node, std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const double v, Double(node, key));
  if (!(v > 0)) return Error(node, key, absl::StrCat("must be > 0, got ", node.Scalar()));
  return v;
}

absl::StatusOr<int> YamlReader::Int(const YAML::Node& node, std::string_view key) const {
  int v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v)) {
    return Error(
        node, key,
        absl::StrCat("expected an integer, got '", IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<int> YamlReader::PositiveInt(const YAML::Node& node, std::string_view key) const {
  int v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v) || v < 1) {
    return Error(
        node, key,
        absl::StrCat("must be an integer >= 1, got '", IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<uint64_t> YamlReader::Uint64(const YAML::Node& node, std::string_view key) const {
  uint64_t v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v)) {
    return Error(node, key,
                 absl::StrCat("expected an unsigned 64-bit integer, got '",
                              IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<bool> YamlReader::Bool(const YAML::Node& node, std::string_view key,
                                      bool yaml11_spellings) const {
  if (IsScalar(node)) {
    if (node.Scalar() == "true" || node.Scalar() == "false") return node.Scalar() == "true";
    bool v = false;
    if (yaml11_spellings && YAML::convert<bool>::decode(node, v)) return v;
  }
  return Error(node, key, "expected true or false");
}

absl::StatusOr<std::vector<double>> YamlReader::Doubles(const YAML::Node& node,
                                                        std::string_view key, int size) const {
  if (!IsSequence(node)) return Error(node, key, "expected a list of numbers");
  if (size >= 0 && static_cast<int>(node.size()) != size) {
    return Error(node, key, absl::StrCat("expected ", size, " numbers, found ", node.size()));
  }
  std::vector<double> out;
  out.reserve(node.size());
  for (const YAML::Node& e : node) {
    AUTOMOMA_ASSIGN_OR_RETURN(const double v, Double(e, key));
    out.push_back(v);
  }
  return out;
}

absl::StatusOr<Eigen::Vector3d> YamlReader::Vector3(const YAML::Node& node,
                                                    std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<double> v, Doubles(node, key, 3));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

absl::StatusOr<std::pair<double, double>> YamlReader::Range(const YAML::Node& node,
                                                            std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<double> v, Doubles(node, key, 2));
  if (v[0] > v[1]) return Error(node, key, absl::StrCat("lower ", v[0], " > upper ", v[1]));
  return std::make_pair(v[0], v[1]);
}

absl::StatusOr<std::map<std::string, double>> YamlReader::DoubleMap(const YAML::Node& node,
                                                                    std::string_view key) const {
  std::map<std::string, double> out;
  if (node.IsDefined() && node.IsNull()) return out;
  if (!IsMap(node)) return Error(node, key, "expected a map of name to number");
  for (const auto& kv : node) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, NonEmptyString(kv.first, key));
    AUTOMOMA_ASSIGN_OR_RETURN(out[name], Double(kv.second, Join(key, name)));
  }
  return out;
}

absl::StatusOr<Eigen::Isometry3d> YamlReader::XyzRpyPose(const YAML::Node& map,
                                                         std::string_view key) const {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (IsMap(map) && map["xyz"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(xyz, Vector3(map["xyz"], Join(key, "xyz")));
  }
  if (IsMap(map) && map["rpy"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(rpy, Vector3(map["rpy"], Join(key, "rpy")));
  }
  return PoseFromXyzRpy(xyz, rpy);
}

}  // namespace automoma
