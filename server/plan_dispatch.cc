// ServerCore's Plan dispatch: calls are queued on the plan batcher, items of
// calls with the same planning context and options are planned in one
// PlanTasks call.
#include <algorithm>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "server/batch_key.h"
#include "server/call_stop.h"
#include "server/context_bytes.h"
#include "server/server_core.h"

namespace automoma::server {

struct ServerCore::PlanCallState {
  PlanCall call;
  PlanDone done;
  std::shared_ptr<const LoadedVkc> vkc;
  std::shared_ptr<const LoadedScene> scene;
  std::shared_ptr<const tasks::PlanningContext> context;
  CallStopLatch stop;

  bool Stopped() { return stop.Stopped(call.stop); }
  absl::Status StopStatus() const {
    return stop.Status("Plan", call.items.size(), "items were planned");
  }
};

absl::StatusOr<std::shared_ptr<const tasks::PlanningContext>> ServerCore::GetPlanningContext(
    const std::string& vkc_id, const std::shared_ptr<const LoadedVkc>& vkc,
    const std::string& scene_id, const std::shared_ptr<const LoadedScene>& scene,
    const std::string& object_element) {
  const std::string key = absl::StrCat(vkc_id, "|", scene_id, "|", object_element);
  if (auto hit = planning_contexts_.Find(key, vkc, scene)) return hit;
  AUTOMOMA_RETURN_IF_ERROR(MakeRoomForContext("planning context", key, scene, /*with_esdf=*/true));
  if (scene) ++esdf_builds_started_;
  // Non-owning: the context is used only while a call holds the VKC entry.
  std::shared_ptr<const Vkc> view(std::shared_ptr<const Vkc>(), &vkc->vkc);
  tasks::PlanningContextOptions options;
  if (scene) options.esdf_resolution = scene->resolution;
  options.sphere_config = vkc->robot_spheres;  // the robot's declared spheres (null: fitted)
  AUTOMOMA_ASSIGN_OR_RETURN(
      std::shared_ptr<const tasks::PlanningContext> context,
      tasks::BuildPlanningContext(view, *vkc->robot, scene ? &scene->scene : nullptr,
                                  object_element, options));
  const uint64_t bytes = ApproxBytes(*context);
  return planning_contexts_.Insert(key, key, std::move(context), bytes, {vkc_id, scene_id}, vkc,
                                   scene);
}

absl::Status ServerCore::SubmitPlan(PlanCall call, PlanDone done) {
  auto state = std::make_shared<PlanCallState>();
  AUTOMOMA_ASSIGN_OR_RETURN(state->vkc, vkcs_.Get(call.vkc_id));
  if (!call.scene_id.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(state->scene, scenes_.Get(call.scene_id));
  } else if (!call.object_element.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("object_element '", call.object_element, "' needs a scene_id"));
  }
  const std::string key = absl::StrCat(call.vkc_id, "|", call.scene_id, "|", call.object_element);
  AUTOMOMA_ASSIGN_OR_RETURN(state->context,
                            GetPlanningContext(call.vkc_id, state->vkc, call.scene_id, state->scene,
                                               call.object_element));
  if (call.items.empty()) return absl::InvalidArgumentError("Plan needs at least one item");
  state->call = std::move(call);
  state->done = std::move(done);
  std::vector<PlanWorkItem> items;
  for (size_t i = 0; i < state->call.items.size(); ++i)
    items.push_back({state, static_cast<int>(i)});
  const std::string context_key = absl::StrCat(key, "|", BatchKey(state->call.options));
  return plan_batcher_->Submit(context_key, std::move(items), &state->stop.stopped,
                               [state](std::vector<tasks::PlanResult> results) {
                                 PlanDone done = std::move(state->done);
                                 if (state->Stopped()) {
                                   done(state->StopStatus());
                                 } else {
                                   done(std::move(results));
                                 }
                               });
}

void ServerCore::PlanBatch(std::span<const BatchItem<PlanWorkItem>> items,
                           std::span<tasks::PlanResult> results) {
  std::vector<tasks::PlanItem> batch;
  std::vector<size_t> slots;
  std::vector<PlanCallState*> calls;
  for (size_t i = 0; i < items.size(); ++i) {
    PlanCallState* state = items[i].item->state.get();
    if (state->Stopped()) {
      results[i].status = state->stop.client_cancelled ? tasks::PlanStatus::kCancelled
                                                       : tasks::PlanStatus::kTimedOut;
      continue;
    }
    if (std::find(calls.begin(), calls.end(), state) == calls.end()) calls.push_back(state);
    batch.push_back(std::move(state->call.items[items[i].item->item]));
    // Randomness keyed by the item's place in ITS call, not in this batch:
    // the answer does not depend on which calls shared the batch.
    batch.back().stream_index = items[i].item->item;
    slots.push_back(i);
  }
  if (batch.empty()) return;
  PlanCallState& first = *calls.front();
  tasks::PlanOptions options = first.call.options;
  options.num_threads = 1;
  absl::StatusOr<std::vector<tasks::PlanResult>> planned =
      tasks::PlanTasks(*first.context, batch, options, BatchStop(calls));
  for (size_t k = 0; k < slots.size(); ++k) {
    if (planned.ok()) {
      results[slots[k]] = std::move((*planned)[k]);
    } else {
      results[slots[k]].status = tasks::PlanStatus::kInvalidInput;
      results[slots[k]].message = std::string(planned.status().message());
    }
  }
}

}  // namespace automoma::server
