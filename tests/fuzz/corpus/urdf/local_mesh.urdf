<?xml version="1.0"?>
<robot name="local_mesh">
  <link name="base">
    <collision><geometry><mesh filename="meshes/finger.stl"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/missing.stl"/></geometry></collision>
  </link>
  <joint name="j" type="continuous">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="l1">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>
