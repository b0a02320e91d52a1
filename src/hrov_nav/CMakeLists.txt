cmake_minimum_required(VERSION 3.16)
project(hrov_nav)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hrov_msgs hrov_common nav_msgs geometry_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hrov_nav_core
  CATKIN_DEPENDS roscpp nodelet pluginlib hrov_msgs hrov_common nav_msgs geometry_msgs tf2_ros
  DEPENDS EIGEN3)

# ROS-free core: built without catkin's include paths, so a core file that includes a ROS
# header does not build (issue 16). hrov_common_core brings hrov_common's headers and Eigen's.
add_library(hrov_nav_core src/core/nav_filter.cpp src/core/consistency.cpp)
target_include_directories(hrov_nav_core PUBLIC include)
target_link_libraries(hrov_nav_core hrov_common_core)

# ROS layer: the nodelet's parameters (shared with test/config_files_test.cpp), the nodelet.
add_library(hrov_nav_ros_options src/ros/options.cpp)
target_link_libraries(hrov_nav_ros_options hrov_nav_core hrov_common_ros)
add_library(hrov_nav_nodelets src/ros/nav_nodelet.cpp)
target_include_directories(hrov_nav_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_nav_nodelets hrov_nav_ros_options hrov_nav_core ${catkin_LIBRARIES})
add_dependencies(hrov_nav_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS hrov_nav_core hrov_nav_ros_options hrov_nav_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/nav_filter_test.cpp test/nav_faults_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test hrov_nav_core gtest_main)
  # Every shipped configuration of the nodelet through its own reading function, a typo refused.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_link_libraries(${PROJECT_NAME}_config_files_test hrov_nav_ros_options gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_BRINGUP_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../hrov_bringup/config")
endif()
