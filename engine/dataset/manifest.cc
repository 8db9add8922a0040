#include "engine/dataset/manifest.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

absl::Status Errno(const std::string& what) {
  return absl::InternalError(absl::StrCat(what, ": ", std::strerror(errno)));
}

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
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("manifest: ", e.what()));
  }
}

absl::StatusOr<Manifest> ReadManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("no manifest at '", path, "'"));
  std::stringstream text;
  text << in.rdbuf();
  auto m = ManifestFromJson(text.str());
  if (!m.ok())
    return absl::Status(m.status().code(), absl::StrCat(path, ": ", m.status().message()));
  return m;
}

absl::Status WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = absl::StrCat(path, ".tmp-", ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return Errno(absl::StrCat("cannot create '", tmp, "'"));
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const absl::Status status = Errno(absl::StrCat("cannot write '", tmp, "'"));
      ::close(fd);
      ::unlink(tmp.c_str());
      return status;
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const absl::Status status = Errno(absl::StrCat("fsync of '", tmp, "' failed"));
    ::close(fd);
    ::unlink(tmp.c_str());
    return status;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const absl::Status status = Errno(absl::StrCat("cannot rename '", tmp, "' to '", path, "'"));
    ::unlink(tmp.c_str());
    return status;
  }
  const std::string dir =
      fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return absl::OkStatus();
}

absl::Status WriteManifest(const std::string& path, const Manifest& manifest) {
  return WriteFileAtomically(path, ManifestToJson(manifest));
}

}  // namespace automoma
