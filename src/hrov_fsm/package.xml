<?xml version="1.0"?>
<package format="2">
  <name>hrov_fsm</name>
  <version>0.1.0</version>
  <description>Operational modes of the HROV (thesis ch. 3), stop-and-ask alerts, references selection (Fig. 7.1) and the logbook.</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>std_msgs</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
