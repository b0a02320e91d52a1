cmake_minimum_required(VERSION 3.16)
project(hrov_avoidance)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS hrov_common hrov_msgs nodelet pluginlib roscpp roslib sensor_msgs std_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS hrov_common hrov_msgs nodelet pluginlib roscpp roslib sensor_msgs std_msgs
  DEPENDS EIGEN3 YAML_CPP
)

# ROS-free core (thesis section 6.3): built without catkin's include paths, so a core file that
# includes a ROS header does not build (issue 16, "enforce the split"). Eigen (a SYSTEM path, not
# exported as a PUBLIC path: catkin_lint) for the core, the nodelet and the tests.
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_core
  src/core/avoider.cpp
  src/core/bk_fuzzy.cpp
  src/core/bk_fuzzy_cli.cpp
  src/core/params.cpp
  src/core/rearm_latch.cpp
  src/core/sections.cpp
  src/core/vertical.cpp
  src/core/yaw_rate_laws.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core hrov_common_core ${YAML_CPP_LIBRARIES})

# rosrun hrov_avoidance bk_fuzzy
add_executable(bk_fuzzy src/tools/bk_fuzzy_main.cpp)
target_link_libraries(bk_fuzzy ${PROJECT_NAME}_core)

# ROS layer: the avoidance nodelet (nodelet_plugins.xml, launch/avoidance.launch).
add_library(${PROJECT_NAME}_nodelets src/ros/avoidance_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core hrov_common_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS bk_fuzzy RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # catkin's GTEST_LIBRARIES carries no main(); use gtest_main when available.
  if(TARGET GTest::gtest_main)
    set(_gtest_main_lib GTest::gtest_main)
    set(_gtest_main_src "")
  else()
    set(_gtest_main_lib "")
    set(_gtest_main_src test/test_main.cpp)
  endif()
  foreach(t sections bk_fuzzy yaw_rate_laws rearm_latch params avoider bk_fuzzy_cli
      veto_scenario vertical)
    catkin_add_gtest(${PROJECT_NAME}_${t}_test test/${t}_test.cpp ${_gtest_main_src})
    target_link_libraries(${PROJECT_NAME}_${t}_test ${PROJECT_NAME}_core ${_gtest_main_lib})
    target_compile_definitions(${PROJECT_NAME}_${t}_test PRIVATE
      HROV_AVOIDANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      HROV_AVOIDANCE_BK_FUZZY_EXE="$<TARGET_FILE:bk_fuzzy>")
  endforeach()
  add_dependencies(${PROJECT_NAME}_bk_fuzzy_cli_test bk_fuzzy)

  # ROS layer: conversions (gtest) and the nodelet reacting to a synthetic obstacle (rostest).
  catkin_add_gtest(${PROJECT_NAME}_ros_conversions_test test/ros_conversions_test.cpp ${_gtest_main_src})
  target_include_directories(${PROJECT_NAME}_ros_conversions_test PRIVATE src/ros)
  target_include_directories(${PROJECT_NAME}_ros_conversions_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_ros_conversions_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${_gtest_main_lib})
  add_dependencies(${PROJECT_NAME}_ros_conversions_test ${catkin_EXPORTED_TARGETS})
  # Every shipped YAML through the nodelet's own reader (issue 16), plus a typo test.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp ${_gtest_main_src})
  target_include_directories(${PROJECT_NAME}_config_files_test PRIVATE src/ros)
  target_include_directories(${PROJECT_NAME}_config_files_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_config_files_test ${PROJECT_NAME}_core hrov_common_ros ${catkin_LIBRARIES} ${_gtest_main_lib})
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE HROV_AVOIDANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  find_package(rostest REQUIRED)
  add_rostest(test/avoidance_nodelet.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(test/avoidance_vertical.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
endif()

# Every launch file is checked by roslaunch (issue 16).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/avoidance.launch)
endif()
