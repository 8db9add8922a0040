#pragma once
// ServerCore: the state behind the handlers — asset policy, the content-hash
// caches of robots, objects and VKCs — and the domain operations the RPCs
// call. No gRPC or proto types here (handlers translate, planner_service.cc);
// this is what tests drive in-process.

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/vkc/vkc.h"
#include "server/asset_policy.h"
#include "server/config.h"
#include "server/lru_cache.h"

namespace automoma::server {

/// Where a request's asset comes from: a server path (checked against the
/// asset roots) or inline text. Inline robot/object YAML may only name files
/// by absolute paths, which are checked the same way.
struct AssetRequest {
  std::string path;
  std::string inline_text;
  std::map<std::string, std::string> package_roots;  // package → server folder
};

template <typename T>
struct Loaded {
  std::string id;
  std::shared_ptr<const T> value;
  bool cache_hit = false;
};

/// A compiled VKC and the ids it was built from.
struct LoadedVkc {
  Vkc vkc;
  std::string robot_id;
  std::string object_id;
  std::shared_ptr<const RobotDescription> robot;  // keeps the robot alive while the VKC is
};

/// A scene and its ESDF over the scene bounds, built once at load.
struct LoadedScene {
  SceneDescription scene;
  std::shared_ptr<const sdf::Esdf> esdf;
  double resolution = 0.02;  // m
};

struct BuildVkcSpec {
  std::string robot_id;
  std::string object_id;
  std::optional<int> grasp_index;   // into the object's grasps, or
  std::optional<Grasp> grasp;       // an explicit grasp
  Eigen::Isometry3d X_W_object = Eigen::Isometry3d::Identity();
  std::map<std::string, double> object_state;  // original object convention; missing → defaults
  std::vector<std::string> task_joints;        // empty → the object's task joints
  ChainConstraint constraint = ChainConstraint::kFixed;
};

/// A kinematic model the FK RPC can evaluate: a robot or a VKC.
struct ModelHandle {
  std::shared_ptr<const void> owner;  // keeps the cache entry alive
  const Model* model = nullptr;
  std::string kind;                   // "robot" or "vkc"
};

class ServerCore {
 public:
  explicit ServerCore(const ServerConfig& config);

  const ServerConfig& config() const { return config_; }
  int worker_threads() const { return worker_threads_; }
  double uptime_s() const;

  absl::StatusOr<Loaded<RobotDescription>> LoadRobot(const AssetRequest& request);
  absl::StatusOr<Loaded<ObjectDescription>> LoadObject(const AssetRequest& request);
  absl::StatusOr<Loaded<LoadedVkc>> BuildVkc(const BuildVkcSpec& spec);
  /// Loads a scene and builds its ESDF at `resolution` (m; 0 = 0.02).
  absl::StatusOr<Loaded<LoadedScene>> LoadScene(const AssetRequest& request, double resolution);
  absl::StatusOr<std::shared_ptr<const LoadedScene>> FindScene(const std::string& id);

  /// A robot or VKC by id (NOT_FOUND says whether it was evicted).
  absl::StatusOr<ModelHandle> FindModel(const std::string& id);

  struct CacheView {
    std::string kind;
    CacheStats stats;
    std::vector<CacheEntryInfo> entries;
  };
  std::vector<CacheView> ListCache(const std::string& kind);
  /// Evicts the ids (or everything unheld when all=true); returns evicted and
  /// in-use ids. Unknown ids are NOT_FOUND.
  absl::StatusOr<std::pair<std::vector<std::string>, std::vector<std::string>>> Evict(
      const std::vector<std::string>& ids, bool all);

 private:
  absl::StatusOr<std::filesystem::path> ResolvePath(const std::string& path) const;
  absl::StatusOr<UrdfLoadOptions> ResolvePackages(const std::map<std::string, std::string>& roots) const;
  /// Checks every `urdf:`, `config:` and `file:` a YAML text names (nested
  /// object configs too) against the asset roots before any loader opens
  /// them, and appends their contents to the content-hash key.
  absl::Status CheckYamlFileRefs(const std::string& text, const std::string& base_dir, const std::string& what,
                                 std::vector<std::string>& key_parts, int depth = 0) const;
  /// Every mesh a loaded tree references must lie inside the asset roots too.
  absl::Status CheckTreeFiles(const KinematicTree& tree) const;

  ServerConfig config_;
  int worker_threads_;
  AssetPolicy policy_;
  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();
  LruCache<RobotDescription> robots_;
  LruCache<ObjectDescription> objects_;
  LruCache<LoadedVkc> vkcs_;
  LruCache<LoadedScene> scenes_;
};

/// Rough resident size of a tree / model, for cache accounting.
uint64_t EstimateBytes(const KinematicTree& tree);
uint64_t EstimateBytes(const Model& model);

}  // namespace automoma::server
