<?xml version="1.0"?>
<package format="2">
  <name>hrov_control</name>
  <version>0.1.0</version>
  <description>Inner loops (PID/PI per DOF), outer loops (waypoint, path following of lines and arcs, mission files) and thrust allocation (thesis eq. 2.21-2.22).</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>nav_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>eigen</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
