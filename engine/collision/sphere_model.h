#pragma once
// Collision-sphere models of robots, objects and virtual kinematic chains.
//
// Frames (kinematic_tree.h notation): W world, L a link of a compiled Model,
// S a sphere centre. A sphere is fixed on its link: centre p_LoS_L, radius r
// (m). After ForwardKinematics, p_WoS_W = X_WL · p_LoS_L.
//
// Two layers:
//  - SphereConfig: a name-keyed description as written in a cuRobo robot
//    YAML (robot_cfg.kinematics: collision_link_names, collision_spheres
//    inline or in a referenced file, collision_sphere_buffer scalar or per
//    link, self_collision_buffer, self_collision_ignore,
//    extra_collision_spheres);
//  - SphereModel: the flat arrays bound to one Model by link name (a robot
//    Model or a VKC Model alike), spheres grouped by link in link order.
//    Links without configured spheres but with collision geometry get
//    fitted spheres — in a VKC that includes every object link and a
//    rigidly attached object. Two fitters:
//      kCovering (default): covering_spheres.h, every point of the geometry
//        inside a sphere (no buffer needed), more overshoot; what makes
//        "spheres clear ⇒ exact checker clear" hold without exception, and
//        measured the better planning model: summit_franka gets 347 spheres
//        in milliseconds (kGreedyCover: 1213 spheres, ~30 s);
//      kGreedyCover: geometry::FitLinkSpheres (engine/geometry/
//        sphere_fit.h), tight spheres whose buffer-inflated union covers
//        ≥ 99 % of the surface (less overshoot, many more spheres on large
//        flat links such as a mobile base).
//    Either way the per-link SphereFitReport (coverage within the fitter's
//    buffer, max gap, overshoot) is kept in SphereModel::fit_report.
//
// Radii. The SphereModel radius is the effective radius used by every cost
// and check: r = r_config + collision_sphere_buffer(link) (cuRobo adds the
// buffer the same way). Self-collision adds the per-link
// self_collision_buffer on top (self_collision.h).
//
// The batch functions below are allocation-free; their inner loops are raw
// pointer kernels (SphereCentersKernel) so they can run as CUDA kernels.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/collision/covering_spheres.h"
#include "engine/common/file_access.h"
#include "engine/geometry/sphere_fit.h"
#include "engine/kinematics/kinematic_tree.h"
#include "engine/kinematics/model.h"
#include "engine/sdf/voxel_grid.h"  // AUTOMOMA_HOST_DEVICE

namespace automoma::collision {

/// Name-keyed spheres and self-collision settings (cuRobo robot YAML).
struct SphereConfig {
  std::string source;  // file it was read from, for messages
  std::vector<std::string> collision_link_names;
  /// Spheres by link name, p_LoS_L and radius (m), without any buffer.
  /// Spheres with a negative radius (cuRobo's disabled placeholders) are
  /// dropped and counted in num_disabled_spheres.
  std::map<std::string, std::vector<SphereSpec>> spheres;
  /// collision_sphere_buffer (m): scalar form, added to every radius ...
  double collision_sphere_buffer = 0.0;
  /// ... or per-link form (dict); links not listed use the scalar.
  std::map<std::string, double> link_sphere_buffer;
  /// self_collision_buffer (m) by link.
  std::map<std::string, double> self_collision_buffer;
  /// self_collision_ignore as unordered link pairs (first < second).
  std::vector<std::pair<std::string, std::string>> self_collision_ignore;
  /// extra_collision_spheres: placeholder counts for attached objects.
  std::map<std::string, int> extra_collision_spheres;
  int num_disabled_spheres = 0;

  /// Total number of (enabled) spheres.
  int num_spheres() const;
  /// Buffer added to the radii of `link`.
  double SphereBuffer(const std::string& link) const;
};

/// Parses cuRobo robot YAML text. The kinematics block is robot_cfg.kinematics,
/// else kinematics, else the document root. `collision_spheres` may be a map
/// (link → list of {center: [x, y, z], radius: r}) or a path to a YAML file,
/// relative to `base_dir`, whose root holds such a map (directly or under
/// `collision_spheres`). Errors: InvalidArgument naming the key and its line
/// ("<source>:L: collision_spheres.panda_link0[1].center: ..."), NotFound for
/// a referenced sphere file, which is opened through `files` (file_access.h;
/// null = every path; a refusal is the resolver's PermissionDenied).
absl::StatusOr<SphereConfig> ParseCuroboSphereConfig(const std::string& yaml_text,
                                                     const std::string& base_dir,
                                                     const std::string& source = "<string>",
                                                     const FileResolver* files = nullptr);
/// Reads a cuRobo robot YAML file (paths relative to its folder), it and its
/// sphere file through `files`.
absl::StatusOr<SphereConfig> ReadCuroboSphereConfig(const std::string& path,
                                                    const FileResolver* files = nullptr);
/// Parses the text of a bare sphere file (what a cuRobo YAML's
/// collision_spheres path names): a map link → [{center, radius}], at the
/// root or under `collision_spheres`. Errors as ParseCuroboSphereConfig's.
absl::StatusOr<SphereConfig> ParseSphereFileText(const std::string& yaml_text,
                                                 const std::string& source = "<string>");

/// Where a link's spheres came from.
enum class SphereSource : std::uint8_t { kNone, kConfig, kFitted, kAttached };

/// Flat sphere arrays bound to a Model. Spheres are sorted by link:
/// link_begin[l] .. link_begin[l + 1] are the spheres of link l.
struct SphereModel {
  int num_links = 0;                    // = model.num_links of the bound Model
  int num_spheres = 0;                  // S
  std::vector<int> link;                // S, link index in the Model
  std::vector<double> center_L;         // 3S, p_LoS_L (m), x y z per sphere
  std::vector<double> radius;           // S, effective radius r (m), buffer included
  std::vector<int> link_begin;          // num_links + 1
  std::vector<double> self_buffer;      // num_links, self_collision_buffer (m)
  std::vector<SphereSource> source;     // num_links
  std::vector<std::string> link_names;  // num_links, copied from the Model
  /// num_links; for fitted links the fitter's report (coverage of surface
  /// samples within SphereModelOptions::fit.collision_buffer, max gap,
  /// overshoot), default (num_spheres 0) for the others.
  std::vector<geometry::SphereFitReport> fit_report;
  std::vector<std::string> warnings;  // config links not in the model, ...

  int num_link_spheres(int l) const { return link_begin[l + 1] - link_begin[l]; }
  double max_radius() const;
};

enum class SphereFitter {
  kGreedyCover,  // geometry::FitLinkSpheres (tight, coverage within a buffer)
  kCovering,     // FitCoveringSpheres (contains the geometry)
};

struct SphereModelOptions {
  /// Fit spheres to links that have collision geometry in the tree but no
  /// spheres in the config.
  bool fit_missing = true;
  SphereFitter fitter = SphereFitter::kCovering;
  /// kGreedyCover options; fit.collision_buffer is also the buffer the
  /// coverage of both fitters' reports is measured with.
  geometry::SphereFitOptions fit;
  /// kCovering options.
  CoveringSphereOptions covering;
  /// Surface samples per link for the report of kCovering fits (0 = none).
  int covering_report_samples = 2000;
  /// A config link that has spheres but is not a link of the Model is an
  /// error (NotFound) unless this is set; then it is skipped with a warning.
  bool skip_unknown_config_links = false;
  /// Links that get no spheres at all (e.g. the manipulated object's
  /// world-fixed body when the static scene already holds it).
  std::vector<std::string> exclude_links;
};

/// Binds spheres to `model` by link name. `tree` (the tree the Model was
/// compiled from; same link names) supplies collision geometry for fitting
/// and may be null (no fitting); `config` may be null (fit everything).
/// Errors: NotFound for an unknown config link (see options), InvalidArgument
/// for an unknown excluded link, and the fitter's errors (bad geometry,
/// missing meshes) naming the link. O(links + spheres) plus the fits
/// (kGreedyCover: ~0.1–0.5 s per link; kCovering: milliseconds).
absl::StatusOr<SphereModel> BuildSphereModel(const Model& model, const KinematicTree* tree,
                                             const SphereConfig* config,
                                             const SphereModelOptions& options = {});

/// Adds spheres given in an object frame O (p_OoS_O) to link `link`, which
/// holds O at X_LO (an attached rigid object; cuRobo's attached_object).
/// Marks the link kAttached. Rebuild any SelfCollisionModel afterwards.
/// InvalidArgument for an unknown link or a negative/non-finite radius. O(S).
absl::Status AttachSpheres(SphereModel& spheres, int link, const Eigen::Isometry3d& X_LO,
                           std::span<const SphereSpec> spheres_O);

/// Removes every sphere of `link` (e.g. to drop an attached object). O(S).
void RemoveLinkSpheres(SphereModel& spheres, int link);

// ---------------------------------------------------------------------------
// Evaluation. Link poses are read as Eigen::Isometry3d storage: 16 doubles
// per link, the column-major 4×4 matrix [R p; 0 1] (Data::X_WL[0].data()).

static_assert(sizeof(Eigen::Isometry3d) == 16 * sizeof(double),
              "Isometry3d must be a plain 4x4 matrix");

/// p_WoS_W = R_WL p_LoS_L + p_WoL_W for s < S. X_WL: 16 doubles per link as
/// above; centers_W: 3S. O(S), no allocation.
AUTOMOMA_HOST_DEVICE inline void SphereCentersKernel(const double* X_WL, const int* link,
                                                     const double* center_L, int num_spheres,
                                                     double* centers_W) {
  for (int s = 0; s < num_spheres; ++s) {
    const double* X = X_WL + 16 * link[s];
    const double* p = center_L + 3 * s;
    double* c = centers_W + 3 * s;
    for (int a = 0; a < 3; ++a) c[a] = X[a] * p[0] + X[4 + a] * p[1] + X[8 + a] * p[2] + X[12 + a];
  }
}

/// p_WoS_W of every sphere (3S doubles, x y z per sphere) from `data` after
/// ForwardKinematics. O(S), no allocation.
void ComputeSphereCenters(const SphereModel& spheres, const Data& data, double* centers_W);

/// Position Jacobians J_s = ∂p_WoS_W/∂q (3 × num_dofs each, world frame),
/// the first three rows of PointJacobian(link_s, p_LoS_L): column d gets
/// m·a_W × (p_WoS − p_WoJ) for a revolute/continuous joint driven by DoF d
/// with multiplier m, axis a_W and origin J, and m·a_W for a prismatic one.
/// Needs ForwardKinematics first; centers_W from ComputeSphereCenters.
/// J: 3·num_dofs·S doubles; sphere s at J + 3·num_dofs·s, column-major 3 ×
/// num_dofs (Eigen::Map<Eigen::Matrix3Xd>(J + 3*n*s, 3, n)). O(S · depth).
void ComputeSphereJacobians(const Model& model, const SphereModel& spheres, const Data& data,
                            const double* centers_W, double* J);

/// Per-thread scratch for one configuration: FK data, sphere centres and
/// the buffers of the costs (sphere_cost.h). Sized once; no allocation after.
struct SphereWorkspace {
  SphereWorkspace(const Model& model, const SphereModel& spheres);
  Data data;
  std::vector<double> centers_W;    // 3S
  std::vector<double> dcost_dc;     // 3S, ∂cost/∂p_WoS_W
  std::vector<double> sphere_cost;  // S
  std::vector<double> link_wrench;  // 6 per link (gradient back-propagation)
  std::vector<double> jacobians;    // 3·num_dofs·S (ComputeSphereJacobians)
};

/// ForwardKinematics(q) then ComputeSphereCenters into ws.centers_W.
/// q: model.num_dofs (assert). O(links + S), no allocation.
void UpdateSpheres(const Model& model, const SphereModel& spheres,
                   const Eigen::Ref<const Eigen::VectorXd>& q, SphereWorkspace& ws);

/// Batch: column k of Q (num_dofs × N) gives column k of centers_W (3S × N,
/// resized here once). Threads over columns (one Data per thread); results
/// do not depend on num_threads. O(N · (links + S)).
void ComputeSphereCentersBatch(const Model& model, const SphereModel& spheres,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                               Eigen::MatrixXd& centers_W, int num_threads = 1);

}  // namespace automoma::collision
