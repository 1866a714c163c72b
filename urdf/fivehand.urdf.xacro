<?xml version="1.0"?>
<!--
  fivehand: a 5-finger, 25-DoF anthropomorphic hand parameterised by hand
  length HL and hand breadth HB (metres), after "Kinematic Design and
  Compliant Grasp Analysis of a 5-Fingered Robotic Hand" (Tables 1-2).

  Render:  xacro fivehand.urdf.xacro HL:=0.19 HB:=0.09 side:=right
  or from Python: fivehand.urdf_string(hl=0.19, hb=0.09, side="right").
  The Python API validates the arguments (ranges in fivehand.parameters);
  rendering this file directly does not.

  Frame (right hand): root link `wrist` at the origin; x distal (toward the
  middle MCP), y radial (toward the thumb), z = x cross y (out of the back of
  the hand; the palm faces -z). The left hand is the mirror image through the
  x-z plane. Positive flexion curls a finger toward the palm; positive
  abduction moves a digit away from the middle finger's axis.
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="fivehand_$(arg side)">

  <xacro:arg name="HL" default="0.19"/>
  <xacro:arg name="HB" default="0.09"/>
  <xacro:arg name="side" default="right"/>
  <xacro:arg name="proportions" default="paper"/>
  <xacro:arg name="radius_scale" default="1.0"/>
  <xacro:arg name="density" default="1100.0"/>

  <xacro:property name="HL" value="$(arg HL)"/>
  <xacro:property name="HB" value="$(arg HB)"/>
  <xacro:property name="proportions" value="$(arg proportions)"/>
  <xacro:property name="radius_scale" value="$(arg radius_scale)"/>
  <xacro:property name="density" value="$(arg density)"/>
  <xacro:property name="s" value="${1 if '$(arg side)' == 'right' else -1}"/>
  <xacro:property name="data" value="${xacro.load_yaml('hand_data.yaml')}"/>

  <xacro:include filename="macros.xacro"/>

  <material name="fivehand_skin">
    <color rgba="0.85 0.72 0.62 1.0"/>
  </material>

  <!-- The palm: a box in the wrist link. -->
  <xacro:property name="bx0" value="${data['palm']['box_x'][0] * HL}"/>
  <xacro:property name="bx1" value="${data['palm']['box_x'][1] * HL}"/>
  <xacro:property name="by0" value="${data['palm']['box_y'][0] * HB}"/>
  <xacro:property name="by1" value="${data['palm']['box_y'][1] * HB}"/>
  <xacro:property name="bt" value="${2.0 * data['palm']['box_half_thickness'] * HB}"/>
  <xacro:property name="palm_mass" value="${density * (bx1 - bx0) * (by1 - by0) * bt}"/>
  <link name="wrist">
    <inertial>
      <origin xyz="${(bx0 + bx1) / 2.0} ${s * (by0 + by1) / 2.0} 0" rpy="0 0 0"/>
      <mass value="${palm_mass}"/>
      <inertia ixx="${palm_mass / 12.0 * ((by1 - by0)**2 + bt**2)}" ixy="0" ixz="0"
               iyy="${palm_mass / 12.0 * ((bx1 - bx0)**2 + bt**2)}" iyz="0"
               izz="${palm_mass / 12.0 * ((bx1 - bx0)**2 + (by1 - by0)**2)}"/>
    </inertial>
    <xacro:shape xyz="${(bx0 + bx1) / 2.0} ${s * (by0 + by1) / 2.0} 0" rpy="0 0 0">
      <geometry><box size="${bx1 - bx0} ${by1 - by0} ${bt}"/></geometry>
    </xacro:shape>
  </link>

  <xacro:thumb/>
  <xacro:long_finger f="index"/>
  <xacro:long_finger f="middle"/>
  <xacro:long_finger f="ring"/>
  <xacro:long_finger f="little"/>

</robot>
