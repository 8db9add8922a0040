#include "engine/validate/collision_world.h"

#include <algorithm>
#include <map>

#include "absl/strings/str_cat.h"

namespace automoma::validate {

absl::StatusOr<SceneCollisionWorld> BuildCollisionWorld(
    const SceneDescription& scene, const std::set<std::string>& exclude_elements,
    const std::set<std::string>& exclude_tags) {
  std::set<std::string> exclude = exclude_elements;
  for (const std::string& name : exclude_elements) {
    if (scene.FindElement(name) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("BuildCollisionWorld: excluded element '",
                                                     name, "' is not an element of scene '",
                                                     scene.name, "'"));
    }
  }
  for (const SceneElement& e : scene.elements) {
    for (const std::string& tag : e.tags) {
      if (exclude_tags.contains(tag)) exclude.insert(e.name);
    }
  }
  SceneCollisionWorld out;
  for (const SceneElement& e : scene.elements) {
    if (e.type == SceneElement::Type::kOctomap && !exclude.contains(e.name))
      out.skipped_octomaps.push_back(e.name);
  }
  const std::vector<SceneShape> shapes = StaticShapes(scene, exclude);
  // Count geometries per (element, link) to decide on "#i" suffixes.
  std::map<std::string, int> count, seen;
  auto base_name = [](const SceneShape& s) {
    return s.link.empty() ? s.element : absl::StrCat(s.element, "/", s.link);
  };
  for (const SceneShape& s : shapes) ++count[base_name(s)];
  for (const SceneShape& s : shapes) {
    const std::string base = base_name(s);
    collision::WorldElement w;
    w.name = count[base] > 1 ? absl::StrCat(base, "#", seen[base]++) : base;
    w.geometry = s.geometry;
    w.X_WG = s.X_WG;
    out.world.elements.push_back(std::move(w));
    out.scene_element.push_back(s.element);
  }
  return out;
}

std::vector<std::string> SceneCollisionWorld::ElementsTagged(const SceneDescription& scene,
                                                             const std::string& tag) const {
  std::vector<std::string> out;
  for (size_t i = 0; i < world.elements.size() && i < scene_element.size(); ++i) {
    const SceneElement* e = scene.FindElement(scene_element[i]);
    if (e != nullptr && std::find(e->tags.begin(), e->tags.end(), tag) != e->tags.end()) {
      out.push_back(world.elements[i].name);
    }
  }
  return out;
}

}  // namespace automoma::validate
