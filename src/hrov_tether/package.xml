<?xml version="1.0"?>
<package format="2">
  <name>hrov_tether</name>
  <version>0.1.0</version>
  <description>
    ANCF tether cable of the HROV (thesis chapter 5, section 7.1.2, appendix C): gradient-deficient
    ANCF beams, hydrodynamic drag and added mass, static equilibrium, the cable wrench on the
    vehicle (5.23)-(5.25) and the tension emergency detector (section 5.5). ROS-free core, and a
    nodelet coupling the cable to the simulation (lockstep participant "tether").
  </description>
  <maintainer email="hrov@example.com">HROV team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>hrov_sim</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
  <test_depend>roslaunch</test_depend>
</package>
