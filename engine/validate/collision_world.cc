#include "engine/validate/collision_world.h"

#include <map>

#include "absl/strings/str_cat.h"

namespace automoma::validate {

absl::StatusOr<SceneCollisionWorld> BuildCollisionWorld(const SceneDescription& scene,
                                                        const std::set<std::string>& exclude_elements,
                                                        const std::set<std::string>& exclude_tags) {
  std::set<std::string> exclude = exclude_elements;
  for (const std::string& name : exclude_elements) {
    if (scene.FindElement(name) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("BuildCollisionWorld: excluded element '", name, "' is not an element of scene '", scene.name, "'"));
    }
  }
  for (const SceneElement& e : scene.elements) {
    for (const std::string& tag : e.tags) {
      if (exclude_tags.contains(tag)) exclude.insert(e.name);
    }
  }
  SceneCollisionWorld out;
  for (const SceneElement& e : scene.elements) {
    if (e.type == SceneElement::Type::kOctomap && !exclude.contains(e.name)) out.skipped_octomaps.push_back(e.name);
  }
  const std::vector<SceneShape> shapes = StaticShapes(scene, exclude);
  // Count geometries per (element, link) to decide on "#i" suffixes.
  std::map<std::string, int> count, seen;
  auto base_name = [](const SceneShape& s) { return s.link.empty() ? s.element : absl::StrCat(s.element, "/", s.link); };
  for (const SceneShape& s : shapes) ++count[base_name(s)];
  for (const SceneShape& s : shapes) {
    const std::string base = base_name(s);
    collision::WorldElement w;
    w.name = count[base] > 1 ? absl::StrCat(base, "#", seen[base]++) : base;
    w.geometry = s.geometry;
    w.X_WG = s.X_WG;
    out.world.elements.push_back(std::move(w));
  }
  return out;
}

}  // namespace automoma::validate
