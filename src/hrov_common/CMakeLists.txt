cmake_minimum_required(VERSION 3.16)
project(hrov_common)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS hrov_msgs nodelet pluginlib roscpp rosgraph_msgs xmlrpcpp)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hrov_common_core hrov_common_ros
  CATKIN_DEPENDS hrov_msgs nodelet pluginlib roscpp rosgraph_msgs xmlrpcpp
  DEPENDS EIGEN3 YAML_CPP)

# ROS-free core: built without catkin's include paths, so a core file that includes a ROS
# header does not build (issue 16, "enforce the split").
add_library(hrov_common_core src/core/thruster_layout.cpp)
target_include_directories(hrov_common_core PUBLIC include)
target_link_libraries(hrov_common_core PUBLIC Eigen3::Eigen)

# Shared ROS layer: the validating parameter loader (hrov_common/ros/param_loader.h) and the
# shared callback thread (hrov_common/ros/shared_callback_thread.h); the lockstep participant,
# frame ids and tick clock are header-only.
add_library(hrov_common_ros src/ros/param_loader.cpp src/ros/shared_callback_thread.cpp)
target_include_directories(hrov_common_ros PUBLIC include)
target_include_directories(hrov_common_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(hrov_common_ros ${catkin_LIBRARIES} ${YAML_CPP_LIBRARIES})
add_dependencies(hrov_common_ros ${catkin_EXPORTED_TARGETS})

# hrov_common/OnSharedThread (nodelet_plugins.xml): another nodelet on the shared thread.
add_library(hrov_common_nodelets src/ros/on_shared_thread_nodelet.cpp)
target_include_directories(hrov_common_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(hrov_common_nodelets hrov_common_ros ${catkin_LIBRARIES})

install(TARGETS hrov_common_core hrov_common_ros hrov_common_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/frames_test.cpp test/thruster_layout_test.cpp test/param_loader_test.cpp)
  target_include_directories(${PROJECT_NAME}_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test hrov_common_core hrov_common_ros gtest_main)
  # Its own main (ros::init), under rostest (a master for the nodelets' node handles); the
  # nodelet plugin must be built for the loader to find it.
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_shared_thread_test test/shared_callback_thread.test
                    test/shared_callback_thread_test.cpp)
  target_include_directories(${PROJECT_NAME}_shared_thread_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_shared_thread_test hrov_common_ros ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_shared_thread_test hrov_common_nodelets)
endif()
