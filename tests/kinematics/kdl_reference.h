#pragma once
// Test-only reference: URDF text → orocos KDL tree, through urdfdom directly
// (the project's loader is not used, so the comparison is independent). The
// conversion follows kdl_parser: a segment per link whose joint sits at the
// joint origin F_PJ with its axis expressed in the parent (F_PJ.M · axis),
// and whose tip is F_PJ. Mimic joints are ordinary KDL joints whose values the
// caller sets from their master (JointValues below).

#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>

#include <map>
#include <string>
#include <vector>

namespace automoma::testing {

struct KdlMimic {
  std::string master;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct KdlReference {
  KDL::Tree tree;
  std::string root;
  std::vector<std::string> links;         // every link, root included
  std::map<std::string, unsigned> q_nr;   // non-fixed joint → index in the KDL joint array
  std::map<std::string, KdlMimic> mimic;  // mimic joint → its master
  std::map<std::string, std::string> joint_of_link;  // link → joint that moves it ("" for root)
};

/// Builds the KDL tree. Commas in scale="..." are replaced by spaces first
/// (urdfdom rejects them). Returns false with `error` set on failure.
bool BuildKdlReference(const std::string& urdf_text, KdlReference& out, std::string& error);

/// KDL joint array for joint values given by name (non-mimic joints; missing
/// ones are 0); mimic joints get multiplier · value(master) + offset,
/// following chains.
KDL::JntArray KdlJointArray(const KdlReference& ref, const std::map<std::string, double>& values);

}  // namespace automoma::testing
