#include "engine/dataset/manifest.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

}  // namespace

const ManifestEntry* Manifest::Find(const std::string& unit) const {
  for (const auto& e : files) {
    if (e.unit == unit) return &e;
  }
  return nullptr;
}

std::string ManifestToJson(const Manifest& m) {
  json j;
  j["format"] = "automoma-manifest/1";
  j["job"] = m.job;
  j["job_hash"] = m.job_hash;
  j["planner"] = m.planner;
  j["seed"] = absl::StrCat(m.seed);
  j["software_version"] = m.software_version;
  j["units_total"] = m.units_total;
  j["files"] = json::array();
  for (const auto& e : m.files) {
    j["files"].push_back({{"unit", e.unit},
                          {"file", e.file},
                          {"scene", e.scene},
                          {"object", e.object},
                          {"grasp", e.grasp},
                          {"task", e.task},
                          {"unit_seed", absl::StrCat(e.unit_seed)},
                          {"attempted", e.attempted},
                          {"valid", e.valid},
                          {"planner_valid", e.planner_valid},
                          {"bytes", e.bytes},
                          {"sha256", e.sha256},
                          {"complete", e.complete},
                          {"compute_s", e.compute_s},
                          {"planning_s", e.planning_s},
                          {"base_travel_m", e.base_travel_m},
                          {"arm_rotation_rad", e.arm_rotation_rad},
                          {"failures", e.failures},
                          {"top_failure", e.top_failure}});
  }
  return j.dump(1) + "\n";
}

absl::StatusOr<Manifest> ManifestFromJson(const std::string& text) {
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != "automoma-manifest/1") {
      return absl::InvalidArgumentError("manifest: unknown format (expected automoma-manifest/1)");
    }
    Manifest m;
    m.job = j.at("job").get<std::string>();
    m.job_hash = j.at("job_hash").get<std::string>();
    m.planner = j.at("planner").get<std::string>();
    if (!absl::SimpleAtoi(j.at("seed").get<std::string>(), &m.seed)) {
      return absl::InvalidArgumentError("manifest: bad seed");
    }
    m.software_version = j.at("software_version").get<std::string>();
    m.units_total = j.at("units_total").get<int>();
    for (const auto& f : j.at("files")) {
      ManifestEntry e;
      e.unit = f.at("unit").get<std::string>();
      e.file = f.at("file").get<std::string>();
      e.scene = f.at("scene").get<std::string>();
      e.object = f.at("object").get<std::string>();
      e.grasp = f.at("grasp").get<std::string>();
      e.task = f.at("task").get<std::string>();
      if (!absl::SimpleAtoi(f.at("unit_seed").get<std::string>(), &e.unit_seed)) {
        return absl::InvalidArgumentError(
            absl::StrCat("manifest: bad unit_seed of '", e.unit, "'"));
      }
      e.attempted = f.at("attempted").get<int>();
      e.valid = f.at("valid").get<int>();
      e.planner_valid = f.value("planner_valid", e.valid);
      e.bytes = f.at("bytes").get<uint64_t>();
      e.sha256 = f.at("sha256").get<std::string>();
      e.complete = f.at("complete").get<bool>();
      e.compute_s = f.at("compute_s").get<double>();
      e.planning_s = f.at("planning_s").get<double>();
      e.base_travel_m = f.at("base_travel_m").get<std::vector<double>>();
      e.arm_rotation_rad = f.at("arm_rotation_rad").get<std::vector<double>>();
      if (f.contains("failures")) e.failures = f.at("failures").get<std::map<std::string, int>>();
      e.top_failure = f.value("top_failure", "");
      m.files.push_back(std::move(e));
    }
    return m;
  } catch (const json::parse_error& e) {
    // parse_error's text quotes the bytes it stopped at: never echo them.
    return absl::InvalidArgumentError(
        absl::StrCat("manifest.json is not valid JSON (at byte ", e.byte, ")"));
  } catch (const json::exception& e) {
    // type_error / out_of_range name types and this code's keys only.
    return absl::InvalidArgumentError(absl::StrCat("manifest: ", e.what()));
  }
}

namespace {

// The folder and file name of a manifest or file path.
absl::StatusOr<std::pair<OutputDir, std::string>> SplitPath(const std::string& path) {
  const fs::path p(path);
  const std::string parent = p.parent_path().empty() ? "." : p.parent_path().string();
  auto dir = OutputDir::Open(parent, /*create=*/false);
  if (!dir.ok()) return dir.status();
  return std::make_pair(*std::move(dir), p.filename().string());
}

absl::StatusOr<Manifest> ReadManifestFile(const OutputDir& dir, const std::string& name) {
  auto text = dir.ReadFile(name, kMaxManifestBytes);
  if (absl::IsNotFound(text.status())) {
    return absl::NotFoundError(absl::StrCat("no manifest at '", dir.PathOf(name), "'"));
  }
  if (!text.ok()) return text.status();
  auto m = ManifestFromJson(*text);
  if (!m.ok()) {
    return absl::Status(m.status().code(),
                        absl::StrCat(dir.PathOf(name), ": ", m.status().message()));
  }
  return m;
}

}  // namespace

absl::StatusOr<Manifest> ReadManifest(const OutputDir& dir) {
  return ReadManifestFile(dir, kManifestName);
}

absl::StatusOr<Manifest> ReadManifest(const std::string& path) {
  auto split = SplitPath(path);
  if (absl::IsNotFound(split.status()))
    return absl::NotFoundError(absl::StrCat("no manifest at '", path, "'"));
  if (!split.ok()) return split.status();
  return ReadManifestFile(split->first, split->second);
}

absl::Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  auto split = SplitPath(path);
  if (!split.ok()) return split.status();
  return split->first.WriteAtomically(split->second, contents);
}

absl::Status WriteManifest(const OutputDir& dir, const Manifest& manifest) {
  return dir.WriteAtomically(kManifestName, ManifestToJson(manifest));
}

absl::Status WriteManifest(const std::string& path, const Manifest& manifest) {
  return WriteFileAtomically(path, ManifestToJson(manifest));
}

}  // namespace automoma
