cmake_minimum_required(VERSION 3.16)
project(hrov_sim)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hrov_msgs hrov_common
  geometry_msgs nav_msgs sensor_msgs std_msgs rosgraph_msgs visualization_msgs tf2_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hrov_sim_core
  CATKIN_DEPENDS roscpp nodelet pluginlib hrov_msgs hrov_common geometry_msgs nav_msgs sensor_msgs std_msgs rosgraph_msgs visualization_msgs tf2_msgs tf2_ros
  DEPENDS EIGEN3)

# ROS-free core: built without catkin's include paths, so a core file that includes a ROS
# header does not build (issue 16). hrov_common_core brings hrov_common's headers and Eigen's.
add_library(hrov_sim_core src/core/vehicle_model.cpp src/core/thrusters.cpp src/core/ocean_current.cpp
  src/core/sensors.cpp src/core/world.cpp src/core/simulator.cpp src/core/faults.cpp
  src/core/tick_profile.cpp)
target_include_directories(hrov_sim_core PUBLIC include)
target_link_libraries(hrov_sim_core hrov_common_core yaml-cpp)

# ROS layer: the nodelets' parameters (shared with test/config_files_test.cpp), the nodelets.
add_library(hrov_sim_ros_options src/ros/options.cpp)
target_link_libraries(hrov_sim_ros_options hrov_sim_core hrov_common_ros)
add_library(hrov_sim_nodelets src/ros/sim_nodelet.cpp)
target_include_directories(hrov_sim_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_sim_nodelets hrov_sim_ros_options hrov_sim_core ${catkin_LIBRARIES})
add_dependencies(hrov_sim_nodelets ${catkin_EXPORTED_TARGETS})

# Perception (worlds, sonar and camera simulators): targets in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/perception.cmake OPTIONAL)

add_executable(sim_bench src/tools/sim_bench.cpp)
target_link_libraries(sim_bench hrov_sim_core)
add_executable(check_world src/tools/check_world.cpp)
target_link_libraries(check_world hrov_sim_core)
add_executable(check_faults src/tools/check_faults.cpp)
target_link_libraries(check_faults hrov_sim_core)

install(TARGETS hrov_sim_core hrov_sim_ros_options hrov_sim_nodelets sim_bench check_world check_faults
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml perception_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/vehicle_model_test.cpp test/world_test.cpp test/faults_test.cpp
    test/tick_profile_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test hrov_sim_core gtest_main)
  # Every shipped configuration of the simulator's nodelets through the nodelets' own reading
  # functions (hrov_sim/ros/options.h), and a typo refused.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_link_libraries(${PROJECT_NAME}_config_files_test hrov_sim_ros_options gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_BRINGUP_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../hrov_bringup/config"
    HROV_SONAR_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../hrov_sonar/config")
endif()
