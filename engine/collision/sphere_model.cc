#include "engine/collision/sphere_model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "absl/strings/str_cat.h"
#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"
#include "engine/common/yaml_reader.h"

namespace automoma::collision {
namespace {

// link → [{center: [x, y, z], radius: r}, ...]
absl::Status ReadSphereMap(const YamlReader& yaml, const YAML::Node& map, SphereConfig* config) {
  if (!map.IsMap())
    return yaml.Error(map, "collision_spheres", "expected a map of link -> sphere list");
  for (const auto& kv : map) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string link,
                              yaml.String(kv.first, "collision_spheres key"));
    const std::string key = absl::StrCat("collision_spheres.", link);
    std::vector<SphereSpec>& out = config->spheres[link];
    if (kv.second.IsNull()) continue;
    if (!kv.second.IsSequence()) return yaml.Error(kv.second, key, "expected a list of spheres");
    for (size_t i = 0; i < kv.second.size(); ++i) {
      const YAML::Node s = kv.second[i];
      const std::string skey = absl::StrCat(key, "[", i, "]");
      if (!s.IsMap()) return yaml.Error(s, skey, "expected {center: [x, y, z], radius: r}");
      AUTOMOMA_RETURN_IF_ERROR(yaml.CheckKeys(s, skey, {"center", "radius"}));
      AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node c, yaml.Required(s, skey, "center"));
      AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node r, yaml.Required(s, skey, "radius"));
      SphereSpec spec;
      AUTOMOMA_ASSIGN_OR_RETURN(spec.p_LoS_L, yaml.Vector3(c, skey + ".center"));
      AUTOMOMA_ASSIGN_OR_RETURN(spec.radius, yaml.Double(r, skey + ".radius"));
      if (spec.radius < 0) {
        ++config->num_disabled_spheres;
        continue;
      }
      out.push_back(spec);
    }
  }
  return absl::OkStatus();
}

// collision_spheres: a path (relative to base_dir) to a YAML file whose root
// holds the sphere map, directly or under `collision_spheres`.
absl::Status ReadSphereFile(const YamlReader& yaml, const YAML::Node& n,
                            const std::string& base_dir, const FileResolver* files,
                            SphereConfig* config) {
  std::filesystem::path p(n.Scalar());
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  const std::string file = p.lexically_normal().string();
  const absl::StatusOr<std::filesystem::path> resolved = ResolveFile(files, file, "sphere file");
  if (!resolved.ok()) return yaml.Annotate(n, "collision_spheres", resolved.status());
  if (!std::filesystem::exists(*resolved)) {
    return absl::NotFoundError(
        absl::StrCat(yaml.Where(n), ": collision_spheres: sphere file '", file, "' not found"));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(*resolved, "sphere file"));
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node sroot, ParseYamlText(text, file));
  const YAML::Node map =
      sroot.IsMap() && sroot["collision_spheres"] ? sroot["collision_spheres"] : sroot;
  return ReadSphereMap(YamlReader(file), map, config);
}

void Sort(std::pair<std::string, std::string>& p) {
  if (p.second < p.first) std::swap(p.first, p.second);
}

}  // namespace

int SphereConfig::num_spheres() const {
  int n = 0;
  for (const auto& [link, s] : spheres) n += static_cast<int>(s.size());
  return n;
}

double SphereConfig::SphereBuffer(const std::string& link) const {
  auto it = link_sphere_buffer.find(link);
  return it == link_sphere_buffer.end() ? collision_sphere_buffer : it->second;
}

absl::StatusOr<SphereConfig> ParseCuroboSphereConfig(const std::string& yaml_text,
                                                     const std::string& base_dir,
                                                     const std::string& source,
                                                     const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, source));
  const YamlReader yaml(source);
  if (!root.IsMap()) return yaml.Error(root, "", "expected a YAML map at the root");
  YAML::Node k = root;
  if (root["robot_cfg"] && root["robot_cfg"]["kinematics"]) {
    k = root["robot_cfg"]["kinematics"];
  } else if (root["kinematics"]) {
    k = root["kinematics"];
  }
  if (!k.IsMap()) return yaml.Error(k, "kinematics", "expected a map");
  SphereConfig config;
  config.source = source;

  if (const YAML::Node n = k["collision_link_names"]; n && !n.IsNull()) {
    if (!n.IsSequence())
      return yaml.Error(n, "collision_link_names", "expected a list of link names");
    for (const auto& e : n) {
      AUTOMOMA_ASSIGN_OR_RETURN(std::string name, yaml.String(e, "collision_link_names"));
      config.collision_link_names.push_back(std::move(name));
    }
  }
  if (const YAML::Node n = k["collision_spheres"]; n && !n.IsNull()) {
    if (n.IsScalar()) {
      AUTOMOMA_RETURN_IF_ERROR(ReadSphereFile(yaml, n, base_dir, files, &config));
    } else {
      AUTOMOMA_RETURN_IF_ERROR(ReadSphereMap(yaml, n, &config));
    }
  }
  if (const YAML::Node n = k["collision_sphere_buffer"]; n && !n.IsNull()) {
    if (n.IsScalar()) {
      AUTOMOMA_ASSIGN_OR_RETURN(config.collision_sphere_buffer,
                                yaml.Double(n, "collision_sphere_buffer"));
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string link,
                                  yaml.String(kv.first, "collision_sphere_buffer"));
        AUTOMOMA_ASSIGN_OR_RETURN(config.link_sphere_buffer[link],
                                  yaml.Double(kv.second, "collision_sphere_buffer." + link));
      }
    } else {
      return yaml.Error(n, "collision_sphere_buffer", "expected a number or a map link -> number");
    }
  }
  if (const YAML::Node n = k["self_collision_buffer"]; n && !n.IsNull()) {
    if (!n.IsMap()) return yaml.Error(n, "self_collision_buffer", "expected a map link -> number");
    for (const auto& kv : n) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string link,
                                yaml.String(kv.first, "self_collision_buffer"));
      AUTOMOMA_ASSIGN_OR_RETURN(config.self_collision_buffer[link],
                                yaml.Double(kv.second, "self_collision_buffer." + link));
    }
  }
  if (const YAML::Node n = k["self_collision_ignore"]; n && !n.IsNull()) {
    if (!n.IsMap())
      return yaml.Error(n, "self_collision_ignore", "expected a map link -> list of links");
    std::set<std::pair<std::string, std::string>> pairs;
    for (const auto& kv : n) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string a,
                                yaml.String(kv.first, "self_collision_ignore"));
      if (kv.second.IsNull()) continue;
      if (!kv.second.IsSequence()) {
        return yaml.Error(kv.second, "self_collision_ignore." + a, "expected a list of link names");
      }
      for (const auto& e : kv.second) {
        AUTOMOMA_ASSIGN_OR_RETURN(const std::string b,
                                  yaml.String(e, "self_collision_ignore." + a));
        if (a == b) continue;
        std::pair<std::string, std::string> p(a, b);
        Sort(p);
        if (pairs.insert(p).second) config.self_collision_ignore.push_back(p);
      }
    }
  }
  if (const YAML::Node n = k["extra_collision_spheres"]; n && !n.IsNull()) {
    if (!n.IsMap()) return yaml.Error(n, "extra_collision_spheres", "expected a map link -> count");
    for (const auto& kv : n) {
      AUTOMOMA_ASSIGN_OR_RETURN(const std::string link,
                                yaml.String(kv.first, "extra_collision_spheres"));
      AUTOMOMA_ASSIGN_OR_RETURN(const double c,
                                yaml.Double(kv.second, "extra_collision_spheres." + link));
      if (c < 0 || c != std::floor(c)) {
        return yaml.Error(kv.second, "extra_collision_spheres." + link,
                          "expected a non-negative integer");
      }
      config.extra_collision_spheres[link] = static_cast<int>(c);
    }
  }
  return config;
}

absl::StatusOr<SphereConfig> ReadCuroboSphereConfig(const std::string& path,
                                                    const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::filesystem::path resolved,
                            ResolveFile(files, path, "sphere config"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "sphere config"));
  return ParseCuroboSphereConfig(text, resolved.parent_path().string(), path, files);
}

absl::StatusOr<SphereConfig> ParseSphereFileText(const std::string& yaml_text,
                                                 const std::string& source) {
  AUTOMOMA_ASSIGN_OR_RETURN(const YAML::Node root, ParseYamlText(yaml_text, source));
  const YAML::Node map =
      root.IsMap() && root["collision_spheres"] ? root["collision_spheres"] : root;
  SphereConfig config;
  config.source = source;
  AUTOMOMA_RETURN_IF_ERROR(ReadSphereMap(YamlReader(source), map, &config));
  return config;
}

double SphereModel::max_radius() const {
  double r = 0.0;
  for (double v : radius) r = std::max(r, v);
  return r;
}

namespace {

// Rebuilds link_begin and num_spheres after the per-sphere arrays changed,
// keeping the spheres grouped by link (stable).
void Regroup(SphereModel& m) {
  const int S = static_cast<int>(m.link.size());
  std::vector<int> order(S);
  for (int s = 0; s < S; ++s) order[s] = s;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return m.link[a] < m.link[b]; });
  std::vector<int> link(S);
  std::vector<double> center(3 * S), radius(S);
  for (int i = 0; i < S; ++i) {
    link[i] = m.link[order[i]];
    radius[i] = m.radius[order[i]];
    for (int a = 0; a < 3; ++a) center[3 * i + a] = m.center_L[3 * order[i] + a];
  }
  m.link = std::move(link);
  m.center_L = std::move(center);
  m.radius = std::move(radius);
  m.num_spheres = S;
  m.link_begin.assign(m.num_links + 1, 0);
  for (int s = 0; s < S; ++s) ++m.link_begin[m.link[s] + 1];
  for (int l = 0; l < m.num_links; ++l) m.link_begin[l + 1] += m.link_begin[l];
}

void Append(SphereModel& m, int link, const SphereSpec& s) {
  m.link.push_back(link);
  m.center_L.insert(m.center_L.end(), {s.p_LoS_L.x(), s.p_LoS_L.y(), s.p_LoS_L.z()});
  m.radius.push_back(s.radius);
}

}  // namespace

absl::StatusOr<SphereModel> BuildSphereModel(const Model& model, const KinematicTree* tree,
                                             const SphereConfig* config,
                                             const SphereModelOptions& options) {
  SphereModel m;
  m.num_links = model.num_links;
  m.link_names = model.link_names;
  m.self_buffer.assign(model.num_links, 0.0);
  m.source.assign(model.num_links, SphereSource::kNone);
  m.fit_report.assign(model.num_links, {});
  std::set<int> excluded;
  for (const std::string& name : options.exclude_links) {
    const int l = model.LinkIndex(name);
    if (l < 0) {
      return absl::InvalidArgumentError(absl::StrCat("BuildSphereModel: excluded link '", name,
                                                     "' is not a link of model '", model.name,
                                                     "'"));
    }
    excluded.insert(l);
  }
  if (config != nullptr) {
    for (const auto& [name, specs] : config->spheres) {
      const int l = model.LinkIndex(name);
      if (l < 0) {
        if (specs.empty()) continue;
        if (!options.skip_unknown_config_links) {
          return absl::NotFoundError(
              absl::StrCat(config->source, ": link '", name, "' has ", specs.size(),
                           " spheres but is not a link of model '", model.name, "'"));
        }
        m.warnings.push_back(
            absl::StrCat(config->source, ": skipped the spheres of unknown link '", name, "'"));
        continue;
      }
      if (excluded.contains(l)) continue;
      const double buffer = config->SphereBuffer(name);
      for (const SphereSpec& s : specs) {
        SphereSpec b = s;
        b.radius = std::max(0.0, s.radius + buffer);
        Append(m, l, b);
      }
      m.source[l] = SphereSource::kConfig;
    }
    for (const auto& [name, buffer] : config->self_collision_buffer) {
      const int l = model.LinkIndex(name);
      if (l < 0) {
        m.warnings.push_back(absl::StrCat(
            config->source, ": self_collision_buffer of unknown link '", name, "' ignored"));
        continue;
      }
      m.self_buffer[l] = buffer;
    }
  }
  if (options.fit_missing && tree != nullptr) {
    for (int l = 0; l < model.num_links; ++l) {
      if (m.source[l] != SphereSource::kNone || excluded.contains(l)) continue;
      // A link the config lists as a collision link but gives no spheres
      // (cuRobo's attached_object placeholder) stays empty.
      const LinkDescription* link = tree->FindLink(model.link_names[l]);
      if (link == nullptr || link->collisions.empty()) continue;
      auto error = [&](const absl::Status& status) {
        return absl::Status(status.code(), absl::StrCat("BuildSphereModel: link '", link->name,
                                                        "': ", status.message()));
      };
      if (options.fitter == SphereFitter::kGreedyCover) {
        auto fitted = geometry::FitLinkSpheres(*link, options.fit);
        if (!fitted.ok()) return error(fitted.status());
        for (const geometry::Sphere& s : fitted->spheres) Append(m, l, {s.p_LoC_L, s.radius});
        m.fit_report[l] = fitted->report;
      } else {
        std::vector<geometry::Sphere> link_spheres;
        geometry::TriangleMesh merged;
        for (const GeometryInstance& g : link->collisions) {
          auto fitted = FitCoveringSpheres(g.geometry, g.X_LG, options.covering);
          if (!fitted.ok()) return error(fitted.status());
          for (const SphereSpec& s : *fitted) {
            Append(m, l, s);
            link_spheres.push_back({s.p_LoS_L, s.radius});
          }
          if (options.covering_report_samples > 0) {
            auto mesh = geometry::MeshFromGeometry(g.geometry);
            if (!mesh.ok()) return error(mesh.status());
            geometry::AppendMesh(geometry::TransformMesh(*mesh, g.X_LG), &merged);
          }
        }
        if (options.covering_report_samples > 0) {
          m.fit_report[l] =
              geometry::EvaluateSpheres(merged, link_spheres, options.fit.collision_buffer,
                                        options.covering_report_samples, options.fit.seed);
        }
        m.fit_report[l].num_spheres = static_cast<int>(link_spheres.size());
      }
      m.source[l] = SphereSource::kFitted;
    }
  }
  Regroup(m);
  return m;
}

absl::Status AttachSpheres(SphereModel& spheres, int link, const Eigen::Isometry3d& X_LO,
                           std::span<const SphereSpec> spheres_O) {
  if (link < 0 || link >= spheres.num_links) {
    return absl::InvalidArgumentError(absl::StrCat("AttachSpheres: link index ", link,
                                                   " out of range [0, ", spheres.num_links, ")"));
  }
  for (const SphereSpec& s : spheres_O) {
    if (!(s.radius >= 0) || !std::isfinite(s.radius) || !s.p_LoS_L.allFinite()) {
      return absl::InvalidArgumentError(
          "AttachSpheres: sphere with a negative or non-finite radius or centre");
    }
  }
  for (const SphereSpec& s : spheres_O) Append(spheres, link, {X_LO * s.p_LoS_L, s.radius});
  spheres.source[link] = SphereSource::kAttached;
  Regroup(spheres);
  return absl::OkStatus();
}

void RemoveLinkSpheres(SphereModel& spheres, int link) {
  if (link < 0 || link >= spheres.num_links) return;
  SphereModel& m = spheres;
  size_t w = 0;
  for (size_t s = 0; s < m.link.size(); ++s) {
    if (m.link[s] == link) continue;
    m.link[w] = m.link[s];
    m.radius[w] = m.radius[s];
    for (int a = 0; a < 3; ++a) m.center_L[3 * w + a] = m.center_L[3 * s + a];
    ++w;
  }
  m.link.resize(w);
  m.radius.resize(w);
  m.center_L.resize(3 * w);
  m.source[link] = SphereSource::kNone;
  m.fit_report[link] = {};
  Regroup(m);
}

void ComputeSphereCenters(const SphereModel& spheres, const Data& data, double* centers_W) {
  assert(static_cast<int>(data.X_WL.size()) == spheres.num_links);
  if (spheres.num_spheres == 0) return;
  SphereCentersKernel(data.X_WL[0].data(), spheres.link.data(), spheres.center_L.data(),
                      spheres.num_spheres, centers_W);
}

void ComputeSphereJacobians(const Model& model, const SphereModel& spheres, const Data& data,
                            const double* centers_W, double* J) {
  const int n = model.num_dofs;
  std::fill(J, J + 3 * n * spheres.num_spheres, 0.0);
  for (int s = 0; s < spheres.num_spheres; ++s) {
    const Eigen::Map<const Eigen::Vector3d> c(centers_W + 3 * s);
    double* Js = J + 3 * n * s;
    for (int k = spheres.link[s]; k >= 0; k = model.parent[k]) {
      const int d = model.dof_of_link[k];
      if (d < 0) continue;
      const Eigen::Isometry3d& X_WK = data.X_WL[k];
      const Eigen::Vector3d a_W = model.dof_multiplier[k] * (X_WK.linear() * model.axis[k]);
      const Eigen::Vector3d col = model.joint_type[k] == JointType::kPrismatic
                                      ? a_W
                                      : Eigen::Vector3d(a_W.cross(c - X_WK.translation()));
      for (int a = 0; a < 3; ++a) Js[3 * d + a] += col[a];
    }
  }
}

SphereWorkspace::SphereWorkspace(const Model& model, const SphereModel& spheres)
    : data(model),
      centers_W(3 * spheres.num_spheres, 0.0),
      dcost_dc(3 * spheres.num_spheres, 0.0),
      sphere_cost(spheres.num_spheres, 0.0),
      link_wrench(6 * model.num_links, 0.0),
      jacobians(static_cast<size_t>(3) * model.num_dofs * spheres.num_spheres, 0.0) {}

void UpdateSpheres(const Model& model, const SphereModel& spheres,
                   const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws) {
  ForwardKinematics(model, ws.data, q);
  ComputeSphereCenters(spheres, ws.data, ws.centers_W.data());
}

void ComputeSphereCentersBatch(const Model& model, const SphereModel& spheres,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                               Eigen::MatrixXd& centers_W, int num_threads) {
  assert(Q.rows() == model.num_dofs);
  const int N = static_cast<int>(Q.cols());
  centers_W.resize(3 * spheres.num_spheres, N);
  auto body = [&](int begin, int end) {
    Data data(model);
    for (int k = begin; k < end; ++k) {
      ForwardKinematics(model, data, Q.col(k));
      ComputeSphereCenters(spheres, data, centers_W.col(k).data());
    }
  };
  const int threads = std::clamp(num_threads, 1, std::max(1, N));
  if (threads == 1) {
    body(0, N);
    return;
  }
  std::vector<std::thread> workers;
  const int chunk = (N + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int b = std::min(N, t * chunk), e = std::min(N, b + chunk);
    if (b < e) workers.emplace_back(body, b, e);
  }
  body(0, std::min(N, chunk));
  for (std::thread& w : workers) w.join();
}

}  // namespace automoma::collision
