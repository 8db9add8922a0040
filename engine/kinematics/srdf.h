#pragma once
// The part of a MoveIt SRDF this project uses: <disable_collisions link1=
// link2= reason=/>, the robot's own list of link pairs that never need a
// self-collision check (adjacent, never in contact, or built into each
// other). Other elements (groups, end effectors, virtual joints) are ignored.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/file_access.h"

namespace automoma {

/// One <disable_collisions> entry of a MoveIt SRDF.
struct DisabledCollision {
  std::string link1, link2, reason;
};

/// The <disable_collisions> entries of SRDF text (other elements are
/// ignored). Errors: InvalidArgument for malformed XML, a root other than
/// <robot>, or an entry without link1/link2 (naming its line).
absl::StatusOr<std::vector<DisabledCollision>> ParseSrdfDisabledCollisions(
    const std::string& srdf_text, const std::string& source = "<string>");
/// Reads an SRDF file through `files` (file_access.h; null = every path).
/// NotFound when absent, the resolver's PermissionDenied, else as above.
absl::StatusOr<std::vector<DisabledCollision>> ReadSrdfDisabledCollisions(
    const std::string& path, const FileResolver* files = nullptr);

}  // namespace automoma
