<?xml version="1.0"?>
<package format="2">
  <name>hrov_common</name>
  <version>0.1.0</version>
  <description>Helpers shared by the HROV stack: a ROS-free core (angles, NED/ENU and FRD/FLU conversions, physical bounds, the BlueROV2 Heavy thruster layout) and one shared ROS layer (validating parameter loader, lockstep participant, frame ids, tick clock, the shared callback thread and its nodelet hrov_common/OnSharedThread).</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>hrov_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>xmlrpcpp</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
