#pragma once
// A small robot written for the self-collision tests: a base box, then
// j1 (about z) → a → j2 (about y) → b → j3 (about y) → tip, each link a
// 5 cm × 5 cm bar. Straight up (q = 0) nothing touches; at the folded pose
// j2 = j3 = 1.5 rad (kFoldingArmRetract) the tip bar points down at x ≈ 0.3 m
// and ends 2.5 cm inside the base box, three joints away from it. The pair
// touches only in folded configurations, so it is not "always colliding".

namespace automoma::testing {

inline constexpr char kFoldingArmUrdf[] = R"(<robot name="folding_arm">
  <link name="base"><collision><geometry><box size="0.8 0.8 0.2"/></geometry></collision></link>
  <link name="a"><collision><origin xyz="0 0 0.15"/><geometry><box size="0.05 0.05 0.3"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.15"/><geometry><box size="0.05 0.05 0.3"/></geometry></collision></link>
  <link name="tip"><collision><origin xyz="0 0 0.175"/><geometry><box size="0.05 0.05 0.35"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="tip"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="1" effort="1"/></joint>
</robot>)";

/// Robot YAML lines for the folded home pose.
inline constexpr char kFoldingArmRetract[] = "retract_config: {j1: 0.0, j2: 1.5, j3: 1.5}\n";

}  // namespace automoma::testing
