<?xml version="1.0"?>
<package format="2">
  <name>hrov_sonar</name>
  <version>0.1.0</version>
  <description>
    Forward-looking sonar obstacle detection (thesis section 6.2 / 7.1.3: power-law
    transform, improved Otsu method, connected components, localisation) and an OctoMap
    of the detected obstacles. ROS-free core library plus command-line tools.
  </description>
  <maintainer email="hrov@example.org">HROV team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>hrov_common</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>

  <exec_depend>hrov_sim</exec_depend>
  <exec_depend>hrov_camera</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-skimage</test_depend>
  <test_depend>python3-numpy</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
  <test_depend>roslaunch</test_depend>
</package>
