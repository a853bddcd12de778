<?xml version="1.0"?>
<!--
  The three-joint arm (2.5, 2.6): mast l1, then joint2, link 2 (l2), joint3,
  link 3 (l3), joint4, link 4 (l4), each link along its own z and each joint
  about +y; then the lateral offset l5 to the torch tip on the torch side.
  With theta1 + theta2 + theta3 + theta4 = pi/2 (2.7) link 4 is level and
  points forward.

  Frames: `torch_tip` is the tip; `torch` is the torch mount, a torch_length
  up the axis from the tip. Both have z along the torch axis towards the tip,
  in the plane perpendicular to link 4, torch_tilt from straight down towards
  the wall; x along link 4 (forward when level).
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="joint_velocity" value="${float('$(arg joint_velocity_limit)')}"/>
  <xacro:property name="joint_effort" value="${float('$(arg joint_effort_limit)')}"/>
  <xacro:property name="mast_bottom" value="${r + deck_height}"/>
  <xacro:property name="torch_radius" value="${0.3 * torch_length}"/>
  <!-- torch axis in link 4's frame: link 4's x is straight down when level -->
  <xacro:property name="axis_x" value="${cos(torch_tilt)}"/>
  <xacro:property name="axis_y" value="${sigma * sin(torch_tilt)}"/>
  <!-- the lateral bar runs from link 4's end to above the torch mount -->
  <xacro:property name="bar_y" value="${sigma * l5 - torch_length * axis_y}"/>

  <joint name="mast_mount" type="fixed">
    <parent link="platform"/>
    <child link="mast"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="mast">
    <visual>
      <origin xyz="0 0 ${(mast_bottom + l1) / 2.0}" rpy="0 0 0"/>
      <geometry><cylinder radius="${1.5 * link_radius}" length="${l1 - mast_bottom}"/></geometry>
      <material name="steel_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 ${(mast_bottom + l1) / 2.0}" rpy="0 0 0"/>
      <geometry><cylinder radius="${1.5 * link_radius}" length="${l1 - mast_bottom}"/></geometry>
    </collision>
    <xacro:cylinder_z_inertial m="${float('$(arg mast_mass)')}" a="${1.5 * link_radius}"
                               h="${l1 - mast_bottom}" xyz="0 0 ${(mast_bottom + l1) / 2.0}"/>
  </link>

  <!-- A link of length `length` along its own z, driven by a joint about +y. -->
  <xacro:macro name="arm_link" params="joint parent child offset length lower upper mass">
    <joint name="${joint}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="0 0 ${offset}" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${lower}" upper="${upper}" effort="${joint_effort}" velocity="${joint_velocity}"/>
    </joint>
    <link name="${child}">
      <visual>
        <origin xyz="0 0 ${length / 2.0}" rpy="0 0 0"/>
        <geometry><cylinder radius="${link_radius}" length="${length}"/></geometry>
        <material name="arm_blue"/>
      </visual>
      <collision>
        <origin xyz="0 0 ${length / 2.0}" rpy="0 0 0"/>
        <geometry><cylinder radius="${link_radius}" length="${length}"/></geometry>
      </collision>
      <xacro:cylinder_z_inertial m="${mass}" a="${link_radius}" h="${length}" xyz="0 0 ${length / 2.0}"/>
    </link>
  </xacro:macro>

  <xacro:arm_link joint="joint2" parent="mast" child="link2" offset="${l1}" length="${l2}"
                  lower="$(arg joint2_lower)" upper="$(arg joint2_upper)" mass="$(arg link2_mass)"/>
  <xacro:arm_link joint="joint3" parent="link2" child="link3" offset="${l2}" length="${l3}"
                  lower="$(arg joint3_lower)" upper="$(arg joint3_upper)" mass="$(arg link3_mass)"/>
  <xacro:arm_link joint="joint4" parent="link3" child="link4" offset="${l3}" length="${l4}"
                  lower="$(arg joint4_lower)" upper="$(arg joint4_upper)" mass="$(arg link4_mass)"/>

  <!-- the lateral bar (A5) at link 4's end, drawn on link 4 -->
  <joint name="lateral_bar_mount" type="fixed">
    <parent link="link4"/>
    <child link="lateral_bar"/>
    <origin xyz="0 0 ${l4}" rpy="0 0 0"/>
  </joint>
  <link name="lateral_bar">
    <visual>
      <origin xyz="0 ${bar_y / 2.0} 0" rpy="${pi/2} 0 0"/>
      <geometry><cylinder radius="${0.8 * link_radius}" length="${fabs(bar_y)}"/></geometry>
      <material name="arm_blue"/>
    </visual>
  </link>

  <!--
    The torch mount. rpy = (pi + sigma*tilt, -pi/2, 0) turns link 4's axes so
    that the new z is the torch axis (cos tilt, sigma sin tilt, 0) and the new
    x is link 4's z; the mount sits torch_length up the axis from the tip,
    which is at (0, sigma*l5, l4) in link 4's frame.
  -->
  <joint name="torch_mount" type="fixed">
    <parent link="link4"/>
    <child link="torch"/>
    <origin xyz="${-torch_length * axis_x} ${sigma * l5 - torch_length * axis_y} ${l4}"
            rpy="${pi + sigma * torch_tilt} ${-pi/2} 0"/>
  </joint>
  <link name="torch">
    <!-- URDF has no cone: the nozzle tapers in three cylinders -->
    <visual>
      <origin xyz="0 0 ${0.25 * torch_length}" rpy="0 0 0"/>
      <geometry><cylinder radius="${torch_radius}" length="${0.5 * torch_length}"/></geometry>
      <material name="torch_red"/>
    </visual>
    <visual>
      <origin xyz="0 0 ${0.625 * torch_length}" rpy="0 0 0"/>
      <geometry><cylinder radius="${0.6 * torch_radius}" length="${0.25 * torch_length}"/></geometry>
      <material name="torch_red"/>
    </visual>
    <visual>
      <origin xyz="0 0 ${0.875 * torch_length}" rpy="0 0 0"/>
      <geometry><cylinder radius="${0.25 * torch_radius}" length="${0.25 * torch_length}"/></geometry>
      <material name="steel_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 ${0.5 * torch_length}" rpy="0 0 0"/>
      <geometry><cylinder radius="${torch_radius}" length="${torch_length}"/></geometry>
    </collision>
    <xacro:cylinder_z_inertial m="${float('$(arg torch_mass)')}" a="${torch_radius}"
                               h="${torch_length}" xyz="0 0 ${0.5 * torch_length}"/>
  </link>
  <joint name="torch_tip_joint" type="fixed">
    <parent link="torch"/>
    <child link="torch_tip"/>
    <origin xyz="0 0 ${torch_length}" rpy="0 0 0"/>
  </joint>
  <xacro:virtual_link name="torch_tip"/>
</robot>
