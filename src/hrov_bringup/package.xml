<?xml version="1.0"?>
<package format="2">
  <name>hrov_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, configuration, scenarios, the scenario runner, metrics and figures of the HROV stack.</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>hrov_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>hrov_common</depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>python3-pyqt5</test_depend>
  <exec_depend>hrov_sim</exec_depend>
  <exec_depend>hrov_nav</exec_depend>
  <exec_depend>hrov_control</exec_depend>
  <exec_depend>hrov_fsm</exec_depend>
  <exec_depend>hrov_comms</exec_depend>
  <exec_depend>hrov_operator</exec_depend>
  <exec_depend>hrov_tether</exec_depend>
  <exec_depend>hrov_sonar</exec_depend>
  <exec_depend>hrov_avoidance</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
