<?xml version="1.0"?>
<package format="2">
  <name>hrov_avoidance</name>
  <version>0.1.0</version>
  <description>
    Obstacle avoidance for the HROV (thesis section 6.3): BK-product fuzzy relation method,
    reactive potential field, gradual manoeuvre and the obstacle emergency/proximity alert
    latches. ROS-free core library plus the bk_fuzzy command-line tool.
  </description>
  <maintainer email="hrov@example.com">HROV team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_common</depend>
  <depend>hrov_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>

  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
  <test_depend>roslaunch</test_depend>
</package>
