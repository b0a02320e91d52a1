<?xml version="1.0"?>
<package format="2">
  <name>hrov_tether</name>
  <version>0.1.0</version>
  <description>
    ANCF tether cable of the HROV (thesis chapter 5, section 7.1.2, appendix C): gradient-deficient
    ANCF beams, hydrodynamic drag and added mass, static equilibrium, the cable wrench on the
    vehicle (5.23)-(5.25) and the tension emergency detector (section 5.5). ROS-free core.
  </description>
  <maintainer email="hrov@example.com">HROV team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <test_depend>rosunit</test_depend>
</package>
