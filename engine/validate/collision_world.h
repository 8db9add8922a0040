#pragma once
// A scene (scene.h) as the static world of the exact checker
// (collision::CollisionWorld): one WorldElement per static shape of
// StaticShapes(scene, exclude), named "element" for primitives and meshes and
// "element/link" for the collision geometries of an object element's links
// (the "#i" suffix is added when one link has several). Octomap elements are
// not shapes (scene.h) and are left out: the report lists them in
// `skipped_octomaps` so a caller can decide.
//
// `exclude_tags` leaves out every element carrying one of the tags. Not
// needed for the floor: keep it and name its elements as
// ValidationContextOptions::floor_elements (ElementsTagged(scene, "floor")),
// so that only the floor-resting links (base, wheels) are excused from it.
// (Wheels resting on it are also tangent to its top face, which FCL's
// box–cylinder test does not count as a contact: tests/validate
// WheelsRestingOnTheFloor; a floor placed 1 mm too high is reported.)

#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/collision/exact_checker.h"
#include "engine/scene/scene.h"

namespace automoma::validate {

struct SceneCollisionWorld {
  collision::CollisionWorld world;
  std::vector<std::string> skipped_octomaps;  // element names
  /// The scene element of each world element (same order as world.elements).
  std::vector<std::string> scene_element;
  /// Names of the world elements that come from scene elements carrying
  /// `tag` (e.g. the floor's, for ValidationContextOptions::floor_elements).
  std::vector<std::string> ElementsTagged(const SceneDescription& scene,
                                          const std::string& tag) const;
};

/// O(total geometries). Errors: InvalidArgument when an excluded name is not
/// an element of the scene (a typo would silently keep the manipulated
/// object in the world).
absl::StatusOr<SceneCollisionWorld> BuildCollisionWorld(
    const SceneDescription& scene, const std::set<std::string>& exclude = {},
    const std::set<std::string>& exclude_tags = {});

}  // namespace automoma::validate
