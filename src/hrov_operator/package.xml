<?xml version="1.0"?>
<package format="2">
  <name>hrov_operator</name>
  <version>0.1.0</version>
  <description>Topside operator station: the scripted operator for headless scenarios (console and teleop to come).</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>hrov_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
