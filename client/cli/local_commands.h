#pragma once
// CLI subcommands that run the engine in-process (no server needed).

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace automoma::cli {

/// `automoma inspect FILE.urdf`: tree, DoF, limits, mesh references, warnings.
absl::Status Inspect(const std::string& urdf_path, std::ostream& out);

/// `automoma fk FILE.urdf --joint NAME=VALUE ... [--link L]`: world poses of
/// the links (all, or those named) as JSON. Unnamed DoF are 0 (or the lower
/// limit when 0 is outside the limits).
absl::Status ForwardKinematicsJson(const std::string& urdf_path, const std::vector<std::string>& joint_assignments,
                                   const std::vector<std::string>& links, std::ostream& out);

/// Parses "NAME=VALUE" pairs; InvalidArgument names the bad entry.
absl::Status ParseJointAssignments(const std::vector<std::string>& assignments, std::map<std::string, double>& out);

}  // namespace automoma::cli
