cmake_minimum_required(VERSION 3.16)
project(hrov_operator)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
catkin_install_python(PROGRAMS scripts/scripted_operator
  scripts/console scripts/joystick scripts/joy_teleop scripts/keyboard_teleop scripts/viz_relay
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
