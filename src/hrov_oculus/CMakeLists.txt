cmake_minimum_required(VERSION 3.16)
project(hrov_oculus)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs hrov_common hrov_sonar message_generation nodelet pluginlib roscpp
  sensor_msgs std_msgs)
find_package(Threads REQUIRED)

add_message_files(FILES OculusPing.msg)
generate_messages(DEPENDENCIES sensor_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs hrov_common hrov_sonar message_runtime nodelet pluginlib roscpp sensor_msgs std_msgs
)

# hrov_common's own headers (angles.h: ROS-free), without the include paths of its catkin
# dependencies.
find_path(HROV_COMMON_INCLUDE_DIR hrov_common/angles.h PATHS ${hrov_common_INCLUDE_DIRS} NO_DEFAULT_PATH)

# ROS-free core: wire format, TCP/UDP client, resampling into the detector layout. Built
# without catkin's include paths and linked with --no-undefined (issue 16, "enforce the split").
include_directories(include ${HROV_COMMON_INCLUDE_DIR})
add_library(${PROJECT_NAME}_core
  src/core/protocol.cpp
  src/core/client.cpp
  src/core/polar_layout.cpp
)
target_link_libraries(${PROJECT_NAME}_core Threads::Threads)
target_link_options(${PROJECT_NAME}_core PRIVATE -Wl,--no-undefined)

# ROS layer (nodelet_plugins.xml, launch/oculus.launch). The parameter reading
# (src/ros/oculus_options.cpp) is shared with test/config_files_test.cpp.
add_library(${PROJECT_NAME}_options STATIC src/ros/oculus_options.cpp)
set_target_properties(${PROJECT_NAME}_options PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(${PROJECT_NAME}_options PUBLIC src/ros)
target_include_directories(${PROJECT_NAME}_options SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_options ${catkin_EXPORTED_TARGETS})
add_library(${PROJECT_NAME}_nodelets src/ros/oculus_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
add_executable(oculus_node src/ros/oculus_node.cpp)
target_include_directories(oculus_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(oculus_node ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS oculus_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Real recorded pings (test/data, liboculus BSD-3) and forged / corrupted packets.
  catkin_add_gtest(hrov_oculus_protocol_test test/protocol_test.cpp test/forge.cpp)
  target_compile_definitions(hrov_oculus_protocol_test PRIVATE
    HROV_OCULUS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  target_link_libraries(hrov_oculus_protocol_test ${PROJECT_NAME}_core gtest_main)

  # The TCP state machine against a small peer of our own on loopback.
  catkin_add_gtest(hrov_oculus_client_test test/client_test.cpp test/forge.cpp)
  target_compile_definitions(hrov_oculus_client_test PRIVATE
    HROV_OCULUS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  target_link_libraries(hrov_oculus_client_test ${PROJECT_NAME}_core gtest_main)

  # Every shipped YAML through the readers the nodes run; typo keys refused.
  catkin_add_gtest(hrov_oculus_config_files_test test/config_files_test.cpp)
  target_compile_definitions(hrov_oculus_config_files_test PRIVATE
    HROV_OCULUS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_include_directories(hrov_oculus_config_files_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(hrov_oculus_config_files_test ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})

  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/oculus.launch)
  roslaunch_add_file_check(launch/oculus_perception.launch)
  # The node end to end (own roscore, loopback peer, the detector): test/pytest.list.
endif()
