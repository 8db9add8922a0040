#include "engine/kinematics/srdf.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/xml_scan_internal.h"

namespace automoma {

absl::StatusOr<std::vector<DisabledCollision>> ParseSrdfDisabledCollisions(
    const std::string& srdf_text, const std::string& source) {
  auto doc = internal::ScanXml(srdf_text);
  if (!doc.ok())
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", doc.status().message()));
  if (doc->elements.empty() || doc->elements[0].tag != "robot") {
    return absl::InvalidArgumentError(absl::StrCat(source, ": the root element must be <robot>"));
  }
  std::vector<DisabledCollision> out;
  for (int c : doc->elements[0].children) {
    const internal::XmlElement& e = doc->elements[c];
    if (e.tag != "disable_collisions") continue;
    const internal::XmlAttribute* l1 = e.Find("link1");
    const internal::XmlAttribute* l2 = e.Find("link2");
    if (l1 == nullptr || l2 == nullptr || l1->value.empty() || l2->value.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ":", e.line, ": <disable_collisions> needs link1 and link2"));
    }
    const internal::XmlAttribute* r = e.Find("reason");
    out.push_back({l1->value, l2->value, r != nullptr ? r->value : ""});
  }
  return out;
}

absl::StatusOr<std::vector<DisabledCollision>> ReadSrdfDisabledCollisions(
    const std::string& path, const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::filesystem::path resolved, ResolveFile(files, path, "SRDF"));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, "SRDF"));
  return ParseSrdfDisabledCollisions(text, path);
}

}  // namespace automoma
