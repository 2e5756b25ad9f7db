<?xml version="1.0"?>
<robot name="bad_number">
  <link name="base"/>
  <joint name="j" type="continuous">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 zero"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l1">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>
