#include "engine/kinematics/srdf.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "engine/kinematics/xml_scan_internal.h"

namespace automoma {

absl::StatusOr<std::vector<DisabledCollision>> ParseSrdfDisabledCollisions(const std::string& srdf_text,
                                                                           const std::string& source) {
  auto doc = internal::ScanXml(srdf_text);
  if (!doc.ok()) return absl::InvalidArgumentError(absl::StrCat(source, ": ", doc.status().message()));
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
      return absl::InvalidArgumentError(absl::StrCat(source, ":", e.line, ": <disable_collisions> needs link1 and link2"));
    }
    const internal::XmlAttribute* r = e.Find("reason");
    out.push_back({l1->value, l2->value, r != nullptr ? r->value : ""});
  }
  return out;
}

absl::StatusOr<std::vector<DisabledCollision>> ReadSrdfDisabledCollisions(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("SRDF '", path, "' not found"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseSrdfDisabledCollisions(ss.str(), path);
}

}  // namespace automoma
