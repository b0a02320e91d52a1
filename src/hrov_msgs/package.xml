<?xml version="1.0"?>
<package format="2">
  <name>hrov_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the HROV stack (SI units, std_msgs/Header on time-stamped data).</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
