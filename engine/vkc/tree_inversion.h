#pragma once
// Re-rooting ("inversion") of an object's kinematic tree at the grasped link
// (DESIGN.md §2 step 2), so that the object can hang from the robot's end
// effector and end at the link that is fixed to the world.
//
// Math. Let the joint path from the old root L0 to the new root Ln be
// j1..jn, joint jk joining L(k-1) (parent) to Lk (child) with fixed origin
// X_k = X_{L(k-1) Jk} and motion M_k(q_k) = M(a_k, q_k) (kinematic_tree.h):
//
//   X_{L0 Ln}(q) = X_1 M_1 X_2 M_2 ... X_n M_n.
//
// Inverting and regrouping so that every factor has the joint form
// "fixed origin × motion" again:
//
//   X_{Ln L0}(q) = [I · M_n⁻¹] [X_n⁻¹ · M_(n-1)⁻¹] ... [X_2⁻¹ · M_1⁻¹] · X_1⁻¹.
//
// So in the inverted tree joint jk joins Lk (parent) to L(k-1) (child); its
// origin is X_(k+1)⁻¹, the inverse of the *previous* path joint's old origin
// (identity for jn, the first one walked from the new root), and its motion
// is M(a_k, −q_k) = M(−a_k, q_k), still about / along the same axis a_k, now
// expressed in Lk's frame (M_k commutes with its own axis).
//
// Link frames. The new root Ln keeps its frame. Every other path link
// L(k-1) gets the frame of its old joint jk, L(k-1)' = L(k-1)·X_k, i.e. its
// original frame sits at X_{L' L} = X_k⁻¹ in the new one. Everything attached
// to such a link — off-path child joint origins X_{L J}, visual, collision and
// inertial origins X_{L G} — is re-expressed as X_{L' •} = X_k⁻¹ · X_{L •}, so
// branches (the other door, the drawers) stay attached with the same world
// transforms and geometry. Links off the path keep their frames. For any
// link, X_W_L(original) = X_W_L'(inverted) · X_NewOld[L].
//
// Joint values. Two conventions (InversionOptions::convention):
//   kNegateAxis (default): path joints get axis −a_k and keep their limits;
//     the inverted joint's value equals the original one (sign +1).
//   kNegateValue (DESIGN.md's wording): the axis is kept, limits become
//     [−upper, −lower], and q_new = −q_old (sign −1).
// Either way, q_new = sign[j] · q_old for every joint j (off-path joints and
// fixed joints have sign +1), so callers can map values back by name.
// Mimic joints anywhere in the tree (on the path or not, source on the path or
// not) are rewritten consistently: q_m = c·q_s + d becomes
// q'_m = (s_m s_s c)·q'_s + s_m d.
//
// Cost: O(links + joints + geometries). Joint and link names are unchanged.

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/kinematics/kinematic_tree.h"

namespace automoma {

struct InversionOptions {
  enum class Convention { kNegateAxis, kNegateValue };
  Convention convention = Convention::kNegateAxis;
};

/// A tree re-rooted at `tree.root_link == new root`, with what is needed to
/// map it back to the original tree.
struct InvertedTree {
  KinematicTree tree;  // rooted at the new root; joints and links in depth-first order
  std::string old_root_link;
  /// Names of the joints on the path, old root side first (j1..jn above).
  std::vector<std::string> path_joints;
  /// Per joint name (every joint of the tree): q_new = sign · q_old, sign ∈ {+1, −1}.
  std::map<std::string, double> joint_sign;
  /// Per link name (every link): X_{L' L}, the pose of the link's original
  /// frame in its frame in the inverted tree (identity off the path and for
  /// the new root).
  std::map<std::string, Eigen::Isometry3d> X_NewOld;

  double Sign(const std::string& joint) const { return joint_sign.at(joint); }
  /// X_{L0' L0}: the old root's original frame in its new frame. The world
  /// pose of the old root is X_W_L0'(inverted) · X_OldRootNewOld().
  const Eigen::Isometry3d& X_OldRootNewOld() const { return X_NewOld.at(old_root_link); }
};

/// Re-roots `object` at `new_root_link` (see the header comment for the math
/// and conventions). A tree already rooted there is returned unchanged (with
/// identity records). Errors (InvalidArgument): `new_root_link` is not a link
/// of the tree (message: "link 'X' is not a link of object 'Y'"), or the tree
/// breaks its invariants (duplicate names, cycles, a link without parent).
absl::StatusOr<InvertedTree> InvertTree(const KinematicTree& object,
                                        const std::string& new_root_link,
                                        const InversionOptions& options = {});

}  // namespace automoma
