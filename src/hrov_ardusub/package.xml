<?xml version="1.0"?>
<package format="2">
  <name>hrov_ardusub</name>
  <version>0.1.0</version>
  <description>The real vehicle's interface: drives a BlueROV2 Heavy running ArduSub over MAVLink 2 (thruster passthrough, sensors, arming, heartbeat watchdog). ROS-free core on C headers generated at build time by pymavlink's mavgen.</description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>python3-lxml</build_depend>
  <depend>roscpp</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>hrov_control</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>eigen</depend>
  <depend>libjsoncpp-dev</depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>hrov_bringup</exec_depend>
  <exec_depend>hrov_nav</exec_depend>
  <exec_depend>hrov_fsm</exec_depend>
  <exec_depend>hrov_comms</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>roslaunch</test_depend>
</package>
