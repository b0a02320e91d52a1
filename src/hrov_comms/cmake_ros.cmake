# ROS layer of hrov_comms (nodelets), included from CMakeLists.txt.
add_library(hrov_comms_nodelets
  src/ros/wired_link_nodelet.cpp
  src/ros/acoustic_gateways.cpp
  src/ros/acoustic_link_nodelet.cpp)
target_include_directories(hrov_comms_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_comms_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(hrov_comms_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS hrov_comms_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/acoustic_waypoint.test DEPENDENCIES hrov_comms_nodelets)
  add_rostest(test/acoustic_console.test DEPENDENCIES hrov_comms_nodelets)
endif()
