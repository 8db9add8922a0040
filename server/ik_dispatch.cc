// ServerCore's SolveIk dispatch: calls are queued on the IK batcher, goals
// of calls with the same model and options are solved in one engine call.
#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/validate/collision_world.h"
#include "server/batch_key.h"
#include "server/call_stop.h"
#include "server/context_bytes.h"
#include "server/server_core.h"

namespace automoma::server {

struct ServerCore::IkCallState {
  IkCall call;
  IkDone done;
  CallStopLatch stop;

  bool Stopped() { return stop.Stopped(call.stop); }
  absl::Status StopStatus() const {
    return stop.Status("SolveIk", call.goals.size(), "goals were solved");
  }
};

absl::Status ServerCore::SubmitIk(IkCall call, IkDone done) {
  if (call.model.empty()) return absl::InvalidArgumentError("SolveIk: no model");
  AUTOMOMA_RETURN_IF_ERROR(ValidateIkOptions(call.model.model(), call.options));
  if (call.check_collision) {
    if (!call.scene_id.empty()) {
      AUTOMOMA_ASSIGN_OR_RETURN(call.scene, scenes_.Get(call.scene_id));
    }
    if (!call.object_element.empty() && call.scene_id.empty()) {
      return absl::InvalidArgumentError("SolveIk: options.object_element needs options.scene_id");
    }
    AUTOMOMA_ASSIGN_OR_RETURN(
        call.collision, GetIkCollisionModel(call.model_id, call.model, call.scene_id, call.scene,
                                            call.object_element));
  } else if (!call.scene_id.empty() || !call.object_element.empty()) {
    return absl::InvalidArgumentError(
        "SolveIk: options.scene_id and options.object_element are only used with "
        "options.check_collision");
  }
  auto state = std::make_shared<IkCallState>();
  state->call = std::move(call);
  state->done = std::move(done);
  std::vector<IkWorkItem> items;
  items.reserve(state->call.goals.size());
  for (size_t g = 0; g < state->call.goals.size(); ++g)
    items.push_back({state, static_cast<int>(g)});
  std::string model_key = state->call.model_id;
  if (state->call.check_collision)
    model_key += "|collision=" + state->call.scene_id + "|" + state->call.object_element;
  const std::string key = absl::StrCat(model_key, "|", BatchKey(state->call.options));
  return ik_batcher_->Submit(key, std::move(items), &state->stop.stopped,
                             [state](std::vector<IkResult> results) {
                               IkDone done = std::move(state->done);
                               if (state->Stopped()) {
                                 done(state->StopStatus());
                               } else {
                                 done(std::move(results));
                               }
                             });
}

void ServerCore::SolveIkBatch(std::span<const BatchItem<IkWorkItem>> items,
                              std::span<IkResult> results) {
  std::vector<IkGoal> goals;
  std::vector<size_t> slots;
  std::vector<IkCallState*> calls;  // distinct, in first-item order
  for (size_t i = 0; i < items.size(); ++i) {
    IkCallState* state = items[i].item->state.get();
    if (state->Stopped()) {
      results[i].outcome =
          state->stop.client_cancelled ? IkOutcome::kCancelled : IkOutcome::kTimedOut;
      continue;
    }
    if (std::find(calls.begin(), calls.end(), state) == calls.end()) calls.push_back(state);
    goals.push_back(std::move(state->call.goals[items[i].item->goal]));  // each goal is solved once
    goals.back().stream_index = items[i].item->goal;
    slots.push_back(i);
  }
  if (goals.empty()) return;
  const IkCall& first = calls.front()->call;  // every call of a context has the same options
  IkOptions options = first.options;
  options.num_threads = 1;  // parallelism comes from the batch workers
  if (std::isfinite(options.time_budget_s))
    options.time_budget_s *= static_cast<double>(goals.size());
  const StopCondition stop = BatchStop(calls);
  absl::StatusOr<std::vector<IkResult>> solved =
      first.collision != nullptr
          ? tasks::SolveCollisionFreeIk(first.model.model(), first.model.vkc(), *first.collision,
                                        goals, options, stop)
      : first.model.vkc() != nullptr ? SolveVkcIk(*first.model.vkc(), goals, options, stop)
                                     : SolveIk(first.model.model(), goals, options, stop);
  for (size_t k = 0; k < slots.size(); ++k) {
    if (solved.ok()) {
      results[slots[k]] = std::move((*solved)[k]);
    } else {
      results[slots[k]].outcome = IkOutcome::kInvalid;
      results[slots[k]].message = std::string(solved.status().message());
    }
  }
}

absl::StatusOr<std::shared_ptr<const tasks::IkCollisionModel>> ServerCore::GetIkCollisionModel(
    const std::string& model_id, const ModelHandle& model, const std::string& scene_id,
    const std::shared_ptr<const LoadedScene>& scene, const std::string& object_element) {
  if (model.empty()) return absl::InvalidArgumentError("SolveIk: no model");
  if (!object_element.empty() && model.vkc() == nullptr) {
    return absl::InvalidArgumentError(
        "SolveIk: options.object_element needs a VKC model (a robot holds no object)");
  }
  if (model.vkc() != nullptr) {
    // The VKC's planning context (one cached context for Plan and SolveIk).
    // The model aliases it: a call holding the model holds the context, so
    // it is not evicted under the call.
    const auto vkc = std::static_pointer_cast<const LoadedVkc>(model.owner());
    AUTOMOMA_ASSIGN_OR_RETURN(std::shared_ptr<const tasks::PlanningContext> context,
                              GetPlanningContext(model_id, vkc, scene_id, scene, object_element));
    struct Holder {
      std::shared_ptr<const tasks::PlanningContext> context;
      tasks::IkCollisionModel model;
    };
    auto holder = std::make_shared<const Holder>(
        Holder{context, tasks::IkCollisionModelFromPlanning(*context)});
    return std::shared_ptr<const tasks::IkCollisionModel>(holder, &holder->model);
  }
  const std::string key = absl::StrCat(model_id, "|", scene_id, "|", object_element);
  if (auto hit = ik_collision_models_.Find(key, model.owner(), scene)) return hit;
  AUTOMOMA_RETURN_IF_ERROR(
      MakeRoomForContext("IK collision model", key, scene, /*with_esdf=*/true));
  std::shared_ptr<const tasks::IkCollisionModel> built;
  {
    std::optional<validate::SceneCollisionWorld> world;
    std::shared_ptr<const sdf::Esdf> esdf;
    if (scene) {
      ++esdf_builds_started_;
      // The floor is left out as in the planner (wheels rest on it).
      std::set<std::string> floor;
      for (const SceneElement& e : scene->scene.elements) {
        if (std::find(e.tags.begin(), e.tags.end(), "floor") != e.tags.end()) floor.insert(e.name);
      }
      AUTOMOMA_ASSIGN_OR_RETURN(world, validate::BuildCollisionWorld(scene->scene, floor));
      AUTOMOMA_ASSIGN_OR_RETURN(sdf::Esdf field, BuildSceneEsdf(scene->scene, scene->scene.bounds,
                                                                scene->resolution, floor));
      esdf = std::make_shared<const sdf::Esdf>(std::move(field));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(
        tasks::IkCollisionModel m,
        tasks::BuildIkCollisionModel(model.robot().tree, model.model(), model.sphere_config(),
                                     world ? &world->world : nullptr, esdf));
    built = std::make_shared<const tasks::IkCollisionModel>(std::move(m));
  }
  const uint64_t bytes = ApproxBytes(*built);
  return ik_collision_models_.Insert(key, key, std::move(built), bytes, {model_id, scene_id},
                                     model.owner(), scene);
}

}  // namespace automoma::server
