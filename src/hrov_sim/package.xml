<?xml version="1.0"?>
<package format="2">
  <name>hrov_sim</name>
  <version>0.1.0</version>
  <description>Headless BlueROV2 Heavy simulator: dynamics (thesis eq. 2.18/2.20/5.25), 8 thrusters, ocean current, navigation sensors, worlds, /clock with lockstep.</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <nodelet plugin="${prefix}/perception_plugins.xml"/>
  </export>
</package>
