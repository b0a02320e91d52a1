cmake_minimum_required(VERSION 3.16)
project(hrov_control)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hrov_msgs hrov_common nav_msgs std_msgs geometry_msgs)
find_package(Eigen3 REQUIRED)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hrov_control_core
  CATKIN_DEPENDS roscpp nodelet pluginlib hrov_msgs hrov_common nav_msgs std_msgs geometry_msgs
  DEPENDS EIGEN3)

# ROS-free core: built without catkin's include paths, so a core file that includes a ROS
# header does not build (issue 16). hrov_common_core brings hrov_common's headers and Eigen's.
add_library(hrov_control_core src/core/pid.cpp src/core/inner_loops.cpp src/core/allocation.cpp
  src/core/mission.cpp src/core/outer_loop.cpp src/core/thruster_monitor.cpp)
target_include_directories(hrov_control_core PUBLIC include)
target_link_libraries(hrov_control_core hrov_common_core)

# ROS layer: the nodelet's parameters (shared with test/config_files_test.cpp), the nodelet.
add_library(hrov_control_ros_options src/ros/options.cpp)
target_link_libraries(hrov_control_ros_options hrov_control_core hrov_common_ros)
add_library(hrov_control_nodelets src/ros/control_nodelet.cpp)
target_include_directories(hrov_control_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_control_nodelets hrov_control_ros_options hrov_control_core ${catkin_LIBRARIES})
add_dependencies(hrov_control_nodelets ${catkin_EXPORTED_TARGETS})
add_executable(check_mission src/tools/check_mission.cpp)
target_link_libraries(check_mission hrov_control_core)
add_executable(wrench_envelope src/tools/wrench_envelope.cpp)
target_link_libraries(wrench_envelope hrov_control_core)

install(TARGETS hrov_control_core hrov_control_ros_options hrov_control_nodelets check_mission wrench_envelope
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY missions DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/pid_test.cpp test/allocation_test.cpp test/mission_test.cpp
    test/thruster_fault_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test hrov_control_core gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test PRIVATE HROV_CONTROL_MISSIONS_DIR="${PROJECT_SOURCE_DIR}/missions")
  # Every shipped configuration of the nodelet through its own reading function, a typo refused.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_link_libraries(${PROJECT_NAME}_config_files_test hrov_control_ros_options gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_BRINGUP_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../hrov_bringup/config")
endif()
