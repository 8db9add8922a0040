<robot name="nan">
  <link name="base"><inertial><mass value="1e308"/><inertia ixx="nan" ixy="0" ixz="0" iyy="inf" iyz="0" izz="-1e308"/></inertial>
    <collision><origin xyz="1e308 -1e308 nan" rpy="inf 0 0"/><geometry><box size="1e308 1e-308 0"/></geometry></collision></link>
  <link name="tip"><visual><geometry><mesh filename="package://ghost/m.stl" scale="nan, 1, 1"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><origin xyz="0 0 1e309"/>
    <axis xyz="1e-320 0 0"/><limit lower="-inf" upper="nan" velocity="1e308" effort="1"/>
    <mimic joint="j" multiplier="nan" offset="inf"/></joint>
</robot>
