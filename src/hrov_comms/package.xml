<?xml version="1.0"?>
<package format="2">
  <name>hrov_comms</name>
  <version>0.1.0</version>
  <description>
    Virtual tether of the HROV (thesis chapter 4, appendix A): schema-driven fixed-length
    field codec, authenticated burst frames (CRC-16, truncated HMAC-SHA256, replay window),
    fragmentation for the acoustic modem, the VQ sonar and DEBT-style camera image codecs
    (section 4.2), and the hrov_codec / codec_bench / vq_codec / debt_codec tools.
  </description>
  <maintainer email="hrov@example.com">HROV team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>hrov_msgs</depend>
  <depend>hrov_common</depend>
  <depend>hrov_fsm</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>yaml-cpp</depend>
  <depend>libssl-dev</depend>
  <depend>libopencv-dev</depend>
  <build_depend>eigen</build_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-numpy</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
  <test_depend>roslaunch</test_depend>
</package>
