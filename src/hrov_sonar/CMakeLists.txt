cmake_minimum_required(VERSION 3.16)
project(hrov_sonar)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS hrov_common hrov_msgs nodelet pluginlib roscpp roslib sensor_msgs std_msgs
  visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hrov_common hrov_msgs nodelet pluginlib roscpp roslib sensor_msgs std_msgs visualization_msgs
  DEPENDS EIGEN3 OCTOMAP OpenCV YAML_CPP
)

# hrov_common's own headers (angles.h, frames.h, limits.h: ROS-free), without the include
# paths of its catkin dependencies.
find_path(HROV_COMMON_INCLUDE_DIR hrov_common/angles.h PATHS ${hrov_common_INCLUDE_DIRS} NO_DEFAULT_PATH)

# ROS-free core: built without catkin's include paths (issue 16, "enforce the split": a core
# file that includes a ROS message header does not compile) and linked with --no-undefined (one
# that calls into roscpp does not link).
include_directories(include ${HROV_COMMON_INCLUDE_DIR})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_core
  src/core/config.cpp
  src/core/detection.cpp
  src/core/geometry.cpp
  src/core/obstacle_map.cpp
  src/core/map_tiles.cpp
  src/core/preprocess.cpp
  src/core/region_classifier.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES} yaml-cpp)
target_link_options(${PROJECT_NAME}_core PRIVATE -Wl,--no-undefined)

# Synthetic frames (test helper, also used by the benchmark and the Python agreement test).
add_library(${PROJECT_NAME}_synthetic STATIC test/synthetic_frames.cpp)
set_target_properties(${PROJECT_NAME}_synthetic PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(${PROJECT_NAME}_synthetic ${OpenCV_LIBS})

# Tools (rosrun hrov_sonar detect_obstacles ...).
add_executable(detect_obstacles src/tools/detect_obstacles.cpp)
target_link_libraries(detect_obstacles ${PROJECT_NAME}_core ${OpenCV_LIBS})
add_executable(detect_sequence src/tools/detect_sequence.cpp)
target_link_libraries(detect_sequence ${PROJECT_NAME}_core ${OpenCV_LIBS})
add_executable(map_bench src/tools/map_bench.cpp)
target_link_libraries(map_bench ${PROJECT_NAME}_core ${OCTOMAP_LIBRARIES})
target_compile_definitions(map_bench PRIVATE HROV_SONAR_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
add_executable(make_synthetic_frame src/tools/make_synthetic_frame.cpp)
target_include_directories(make_synthetic_frame PRIVATE test)
target_link_libraries(make_synthetic_frame ${PROJECT_NAME}_synthetic ${OpenCV_LIBS})

# ROS layer: the detection / OctoMap nodelet (nodelet_plugins.xml, launch/perception.launch).
# Its parameter reading (src/ros/detection_options.cpp) is a library of its own, shared with
# test/config_files_test.cpp.
add_library(${PROJECT_NAME}_options STATIC src/ros/detection_options.cpp)
set_target_properties(${PROJECT_NAME}_options PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(${PROJECT_NAME}_options PUBLIC src/ros)
target_include_directories(${PROJECT_NAME}_options SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_options ${catkin_EXPORTED_TARGETS})
add_library(${PROJECT_NAME}_nodelets src/ros/detection_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES}
                      ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS detect_obstacles detect_sequence make_synthetic_frame map_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
catkin_install_python(PROGRAMS scripts/detect_skimage.py scripts/bench_detection.py scripts/eval_fls_dataset.py
  scripts/fls_region_features.py
  scripts/fit_region_classifier.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(FILES scripts/sonar_paths.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(hrov_sonar_detection_test test/detection_test.cpp)
  target_include_directories(hrov_sonar_detection_test PRIVATE test)
  target_link_libraries(hrov_sonar_detection_test ${PROJECT_NAME}_core ${PROJECT_NAME}_synthetic
                        ${OpenCV_LIBS})

  catkin_add_gtest(hrov_sonar_config_test test/config_test.cpp)
  target_compile_definitions(hrov_sonar_config_test PRIVATE
    HROV_SONAR_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_link_libraries(hrov_sonar_config_test ${PROJECT_NAME}_core)

  catkin_add_gtest(hrov_sonar_obstacle_map_test test/obstacle_map_test.cpp)
  target_include_directories(hrov_sonar_obstacle_map_test PRIVATE test)
  target_link_libraries(hrov_sonar_obstacle_map_test ${PROJECT_NAME}_core ${PROJECT_NAME}_synthetic
                        ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES})

  catkin_add_gtest(hrov_sonar_map_tiles_test test/map_tiles_test.cpp)
  target_link_libraries(hrov_sonar_map_tiles_test ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(hrov_sonar_ros_conversions_test test/ros_conversions_test.cpp)
  target_include_directories(hrov_sonar_ros_conversions_test PRIVATE src/ros)
  target_include_directories(hrov_sonar_ros_conversions_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(hrov_sonar_ros_conversions_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${OpenCV_LIBS} gtest_main)
  add_dependencies(hrov_sonar_ros_conversions_test ${catkin_EXPORTED_TARGETS})

  # Every shipped YAML through the readers the nodes run; typo keys refused.
  catkin_add_gtest(hrov_sonar_config_files_test test/config_files_test.cpp)
  target_compile_definitions(hrov_sonar_config_files_test PRIVATE
    HROV_SONAR_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_include_directories(hrov_sonar_config_files_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(hrov_sonar_config_files_test ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})

  # Closed loop with perception in ship_field (uses hrov_bringup/launch/sim.launch at run time).
  find_package(rostest REQUIRED)
  add_rostest(test/ship_field_perception.test DEPENDENCIES ${PROJECT_NAME}_nodelets)

  # The scikit-image agreement test runs under pytest from test/pytest.list (make test).
endif()

# Every launch file is checked by roslaunch (issue 16).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/perception.launch)
endif()
