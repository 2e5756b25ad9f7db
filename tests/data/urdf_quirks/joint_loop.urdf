<?xml version="1.0"?>
<!-- found by fuzz_urdf: a joint whose parent is its own child left link2 and tip out of the tree -->
<robot name="joint_loop">
  <link name="base">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="link2"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>
