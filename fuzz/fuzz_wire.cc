// libFuzzer harness: request bytes → the request protos → the wire
// conversions of server/wire_conversion.h (the checks every handler runs
// before the engine sees a value), and the results back to the wire.
//
// Input byte 0 picks the request type (kRequestTypes), the rest is parsed
// with ParseFromArray; bytes that do not parse are skipped. Joint vectors,
// IK goals and plan items are converted against a real model: summit_franka
// (configs/robots) and its VKC holding base_cabinet_drawer (configs/objects),
// built once at start-up.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "automoma/v1/planner.pb.h"
#include "engine/kinematics/robot.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/vkc.h"
#include "engine/vkc/vkc_task.h"
#include "fuzz/fuzz_common.h"
#include "server/model_handle.h"
#include "server/wire_conversion.h"

namespace {

using namespace automoma;
using namespace automoma::server;

struct Models {
  ModelHandle robot;
  ModelHandle vkc;
};

[[noreturn]] void SetupFailed(const absl::Status& status) {
  std::fprintf(stderr, "fuzz_wire: setup failed: %s\n", status.ToString().c_str());
  std::abort();  // the fixtures, not the code under test
}

const Models& GetModels() {
  static const Models* const models = [] {
    const FileResolver* files = &fuzz::Fixtures();
    auto robot =
        LoadRobotConfig((fuzz::SourceDir() / "configs/robots/summit_franka.yaml").string(), files);
    if (!robot.ok()) SetupFailed(robot.status());
    UrdfLoadOptions options;
    options.files = files;
    auto object = LoadObjectConfig(
        (fuzz::SourceDir() / "configs/objects/base_cabinet_drawer.yaml").string(), options);
    if (!object.ok()) SetupFailed(object.status());
    auto shared_robot = std::make_shared<const RobotDescription>(*std::move(robot));
    auto task = MakeVkcTask(*shared_robot, *object, object->grasps.at(0), VkcTaskSpec{});
    if (!task.ok()) SetupFailed(task.status());
    auto vkc = BuildVkc(MakeVkcRobot(*shared_robot), object->tree, *task);
    if (!vkc.ok()) SetupFailed(vkc.status());
    auto loaded = std::make_shared<LoadedVkc>();
    loaded->vkc = *std::move(vkc);
    loaded->robot_id = "robot";
    loaded->object_id = "object";
    loaded->robot = shared_robot;
    auto loaded_robot = std::make_shared<LoadedRobot>();
    loaded_robot->robot = *shared_robot;
    return new Models{ModelHandle(std::shared_ptr<const LoadedRobot>(loaded_robot)),
                      ModelHandle(std::shared_ptr<const LoadedVkc>(loaded))};
  }();
  return *models;
}

template <typename Proto>
bool Parse(const uint8_t* data, size_t size, Proto* proto) {
  return proto->ParseFromArray(data, static_cast<int>(size));
}

void Asset(const v1::AssetSource& source) { (void)AssetFromWire(source, "config"); }

void BuildVkcRequest(const v1::BuildVkcRequest& request) {
  if (request.has_grasp_pose()) (void)PoseFromWire(request.grasp_pose().x_hg(), "grasp_pose.X_HG");
  if (request.has_x_wo()) {
    auto X = PoseFromWire(request.x_wo(), "X_WO");
    if (X.ok()) {
      v1::Pose back;
      PoseToWire(*X, &back);
    }
  }
  (void)JointMapFromWire(request.object_state(), "object_state");
}

void States(const google::protobuf::RepeatedPtrField<v1::JointVector>& states,
            const ModelHandle& handle) {
  const auto& dofs = handle.model().dof_names;
  for (const auto& joints : states) {
    auto x = StateFromWire(joints, dofs, "configurations");
    if (x.ok()) {
      v1::JointVector back;
      StateToWire(*x, dofs, &back);
    }
  }
}

void SolveIk(const v1::SolveIkRequest& request, const ModelHandle& handle) {
  (void)IkOptionsFromWire(request.options(), handle);
  for (int g = 0; g < request.goals_size(); ++g) (void)IkGoalFromWire(request.goals(g), handle, g);
}

void Plan(const v1::PlanRequest& request, const Vkc& vkc) {
  (void)PlanOptionsFromWire(request.options());
  for (int i = 0; i < request.items_size(); ++i) (void)PlanItemFromWire(request.items(i), vkc, i);
}

void Validate(const v1::ValidateRequest& request, const Vkc& vkc) {
  (void)ValidationOptionsFromWire(request.options(), "options");
  for (const auto& trajectory : request.trajectories()) {
    auto X = TrajectoryFromWire(trajectory, vkc.model.dof_names, "trajectories");
    if (X.ok()) {
      v1::Trajectory back;
      TrajectoryToWire(X->first, X->second, vkc.model.dof_names, &back);
    }
  }
}

}  // namespace

/// Byte 0 of an input, modulo this count: which request the rest is.
constexpr int kRequestTypes = 9;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Models& models = GetModels();
  const Vkc& vkc = *models.vkc.vkc();
  const uint8_t type = data[0] % kRequestTypes;
  ++data;
  --size;
  switch (type) {
    case 0: {
      v1::LoadRobotRequest r;
      if (Parse(data, size, &r)) Asset(r.config());
      break;
    }
    case 1: {
      v1::LoadObjectRequest r;
      if (Parse(data, size, &r)) Asset(r.config());
      break;
    }
    case 2: {
      v1::LoadSceneRequest r;
      if (Parse(data, size, &r)) Asset(r.scene());
      break;
    }
    case 3: {
      v1::BuildVkcRequest r;
      if (Parse(data, size, &r)) BuildVkcRequest(r);
      break;
    }
    case 4: {
      v1::ForwardKinematicsRequest r;
      if (!Parse(data, size, &r)) break;
      States(r.configurations(), models.robot);
      States(r.configurations(), models.vkc);
      break;
    }
    case 5: {
      v1::SolveIkRequest r;
      if (!Parse(data, size, &r)) break;
      SolveIk(r, models.robot);
      SolveIk(r, models.vkc);
      break;
    }
    case 6: {
      v1::PlanRequest r;
      if (Parse(data, size, &r)) Plan(r, vkc);
      break;
    }
    case 7: {
      v1::ValidateRequest r;
      if (Parse(data, size, &r)) Validate(r, vkc);
      break;
    }
    case 8: {
      v1::GenerateDatasetRequest r;
      if (Parse(data, size, &r)) Asset(r.job());
      break;
    }
  }
  return 0;
}
