<?xml version="1.0"?>
<!-- A simple, documented approximation of the RT-1 walking-assist robot (RT.WORKS): a rolling
     base whose forward motion is a driven prismatic joint (the wheels turn with it and are shown
     only), a handle bar on an adjustable-height post, and force sensors in the handle (sinew reads
     them as the force the hand applies to the handle link). Dimensions and masses are round
     figures for a rollator-sized robot, not the manufacturer's. x is forward, y up. -->
<robot name="rt1_walker">
  <link name="ground_frame">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="base">
    <inertial><origin xyz="0 0.15 0"/><mass value="25"/><inertia ixx="0.6" iyy="0.9" izz="0.5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.15 0"/><geometry><box size="0.6 0.12 0.5"/></geometry></collision>
  </link>
  <link name="post">
    <inertial><origin xyz="0 0.35 0"/><mass value="3"/><inertia ixx="0.05" iyy="0.002" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="handle">
    <inertial><mass value="1.0"/><inertia ixx="0.02" iyy="0.02" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.016" length="0.5"/></geometry></collision>
  </link>
  <link name="wheel_front_left"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.0016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_front_right"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.0016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_rear_left"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.0016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_rear_right"><inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.0016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="drive" type="prismatic">
    <parent link="ground_frame"/><child link="base"/><axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.0" effort="400" velocity="1.0"/>
  </joint>
  <joint name="handle_lift" type="prismatic">
    <parent link="base"/><child link="post"/><origin xyz="-0.2 0.25 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.4" effort="600" velocity="0.2"/>
  </joint>
  <joint name="handle_mount" type="fixed">
    <parent link="post"/><child link="handle"/><origin xyz="0 0.75 0"/>
  </joint>
  <joint name="wheel_front_left_axle" type="continuous">
    <parent link="base"/><child link="wheel_front_left"/><origin xyz="0.25 0.08 -0.22"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="wheel_front_right_axle" type="continuous">
    <parent link="base"/><child link="wheel_front_right"/><origin xyz="0.25 0.08 0.22"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="wheel_rear_left_axle" type="continuous">
    <parent link="base"/><child link="wheel_rear_left"/><origin xyz="-0.25 0.08 -0.22"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="wheel_rear_right_axle" type="continuous">
    <parent link="base"/><child link="wheel_rear_right"/><origin xyz="-0.25 0.08 0.22"/><axis xyz="0 0 1"/>
  </joint>
</robot>
