#include "server/batch_key.h"

#include <type_traits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace automoma::server {
namespace {

class KeyWriter {
 public:
  template <typename... T>
  KeyWriter& Add(const T&... values) {
    (AddOne(values), ...);
    return *this;
  }
  std::string str() const { return key_; }

 private:
  void AddOne(double v) { absl::StrAppendFormat(&key_, "%a|", v); }
  void AddOne(bool v) { key_ += v ? "1|" : "0|"; }
  template <typename T>
  requires std::is_integral_v<T> || std::is_enum_v<T>
  void AddOne(T v) { absl::StrAppend(&key_, static_cast<int64_t>(v), "|"); }
  void AddOne(const Eigen::VectorXd& v) {
    absl::StrAppend(&key_, "[", v.size(), ":");
    for (Eigen::Index i = 0; i < v.size(); ++i) AddOne(v[i]);
    key_ += "]";
  }
  // Cost terms are compared by identity: the same term objects, in order.
  void AddOne(const std::vector<std::shared_ptr<const IkCostTerm>>& costs) {
    absl::StrAppend(&key_, "costs", costs.size(), ":");
    for (const auto& c : costs)
      absl::StrAppendFormat(&key_, "%p,", static_cast<const void*>(c.get()));
    key_ += "|";
  }
  void AddOne(const IkTolerance& t) {
    const auto& [position, rotation] = t;
    Add(position, rotation);
  }
  void AddOne(const validate::ValidationOptions& v) {
    const auto& [max_position_drift, max_rotation_drift, check_limits, check_collision,
                 motion_resolution, limit_tolerance] = v;
    Add(max_position_drift, max_rotation_drift, check_limits, check_collision, motion_resolution,
        limit_tolerance);
  }

  std::string key_;
};

}  // namespace

std::string BatchKey(const IkOptions& o) {
  const auto& [tolerance, num_seeds, seeds_per_wave, enough_solutions, max_iterations,
               time_budget_s, num_threads, random_seed, perturbations_per_seed, seed_perturbation,
               unbounded_sampling_range, joint_weights, orientation_weight, retract_config,
               retract_gain, limit_mode, initial_damping, convergence_fraction, stall_iterations,
               stall_decrease, costs, unique_distance, max_clusters, cluster_seed] = o;
  return KeyWriter()
      .Add(tolerance, num_seeds, seeds_per_wave, enough_solutions, max_iterations, time_budget_s,
           num_threads, random_seed, perturbations_per_seed, seed_perturbation,
           unbounded_sampling_range, joint_weights, orientation_weight, retract_config,
           retract_gain, limit_mode, initial_damping, convergence_fraction, stall_iterations,
           stall_decrease, costs, unique_distance, max_clusters, cluster_seed)
      .str();
}

std::string BatchKey(const tasks::PlanOptions& o) {
  const auto& [num_waypoints, dt, ik_seeds, ik_clusters, ik_iterations, ik_filter_first,
               max_pair_yaw, max_pairs, trajopt_seeds, trajopt_iterations, interpolation_dt,
               fixed_base, random_seed, num_threads, time_budget_s, validate, validation] = o;
  return KeyWriter()
      .Add(num_waypoints, dt, ik_seeds, ik_clusters, ik_iterations, ik_filter_first, max_pair_yaw,
           max_pairs, trajopt_seeds, trajopt_iterations, interpolation_dt, fixed_base, random_seed,
           num_threads, time_budget_s, validate, validation)
      .str();
}

std::string BatchKey(const tasks::RobotMotionOptions& o) {
  const auto& [geometric_seeds, geometric_time_budget_s, ramp_waypoints, max_spline_repairs] = o;
  return KeyWriter()
      .Add(geometric_seeds, geometric_time_budget_s, ramp_waypoints, max_spline_repairs)
      .str();
}

}  // namespace automoma::server
