cmake_minimum_required(VERSION 3.16)
project(hrov_fsm)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hrov_msgs hrov_common std_msgs)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hrov_fsm_core
  CATKIN_DEPENDS roscpp nodelet pluginlib hrov_msgs hrov_common std_msgs)

# ROS-free core: built without catkin's include paths, so a core file that includes a ROS
# header does not build (issue 16). hrov_common_core brings hrov_common's headers.
add_library(hrov_fsm_core src/core/mode_machine.cpp src/core/reference_selection.cpp src/core/logbook.cpp
  src/core/mode_watch.cpp)
target_include_directories(hrov_fsm_core PUBLIC include)
target_link_libraries(hrov_fsm_core hrov_common_core)

# ROS layer: the nodelets' parameters (shared with test/config_files_test.cpp), the nodelets.
add_library(hrov_fsm_ros_options src/ros/options.cpp)
target_link_libraries(hrov_fsm_ros_options hrov_fsm_core hrov_common_ros)
add_library(hrov_fsm_nodelets src/ros/fsm_nodelet.cpp src/ros/refsel_nodelet.cpp)
target_include_directories(hrov_fsm_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_fsm_nodelets hrov_fsm_ros_options hrov_fsm_core ${catkin_LIBRARIES})
add_dependencies(hrov_fsm_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS hrov_fsm_core hrov_fsm_ros_options hrov_fsm_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/mode_machine_test.cpp test/reference_selection_test.cpp
    test/mode_watch_test.cpp test/mode_schedule_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test hrov_fsm_core gtest_main)
  # Every shipped configuration of the nodelets through their own reading functions, a typo refused.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_link_libraries(${PROJECT_NAME}_config_files_test hrov_fsm_ros_options gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_BRINGUP_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../hrov_bringup/config")
  # The mode machine killed (SIGKILL) with one process per node (use_nodelets:=false).
  find_package(rostest REQUIRED)
  add_rostest(test/mode_watch.test DEPENDENCIES hrov_fsm_nodelets)
  add_rostest(test/co_control.test DEPENDENCIES hrov_fsm_nodelets)
endif()
