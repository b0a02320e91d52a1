cmake_minimum_required(VERSION 3.16)
project(hrov_ardusub)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
find_package(catkin REQUIRED COMPONENTS roscpp hrov_msgs hrov_common hrov_control std_msgs std_srvs sensor_msgs)
find_package(Eigen3 REQUIRED)
find_package(jsoncpp REQUIRED)

# MAVLink 2 C headers generated from the pinned pymavlink (scripts/requirements-mavlink.txt,
# installed into .deps/pymavlink by scripts/setup.sh) into the build tree.
set(HROV_PYMAVLINK_DIR "${CMAKE_SOURCE_DIR}/../.deps/pymavlink" CACHE PATH
    "pymavlink installed by scripts/install-pymavlink.sh (its mavgen and message definitions)")
set(_mavgen "${HROV_PYMAVLINK_DIR}/bin/mavgen.py")
set(_dialect "${HROV_PYMAVLINK_DIR}/pymavlink/dialects/v20/ardupilotmega.xml")
if(NOT EXISTS "${_mavgen}" OR NOT EXISTS "${_dialect}")
  message(FATAL_ERROR "hrov_ardusub: pymavlink not found in ${HROV_PYMAVLINK_DIR}; run scripts/setup.sh "
                      "(or scripts/install-pymavlink.sh), or set HROV_PYMAVLINK_DIR")
endif()
# Into the devel space's include directory (like message headers), under hrov_ardusub_mavlink/.
set(HROV_MAVLINK_INCLUDE_DIR "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/hrov_ardusub_mavlink")
file(GLOB _dialect_xml "${HROV_PYMAVLINK_DIR}/pymavlink/dialects/v20/*.xml")
add_custom_command(
  OUTPUT "${HROV_MAVLINK_INCLUDE_DIR}/ardupilotmega/mavlink.h"
  COMMAND ${CMAKE_COMMAND} -E remove_directory "${HROV_MAVLINK_INCLUDE_DIR}"
  COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${HROV_PYMAVLINK_DIR}"
          ${PYTHON_EXECUTABLE} "${HROV_PYMAVLINK_DIR}/bin/mavgen.py" --lang=C --wire-protocol=2.0
          "--output=${HROV_MAVLINK_INCLUDE_DIR}"
          "${_dialect}" > "${CMAKE_CURRENT_BINARY_DIR}/mavgen.log"
  DEPENDS ${_dialect_xml}
  COMMENT "hrov_ardusub: generating MAVLink 2 C headers (ardupilotmega) with mavgen")
add_custom_target(${PROJECT_NAME}_mavlink_headers DEPENDS "${HROV_MAVLINK_INCLUDE_DIR}/ardupilotmega/mavlink.h")

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS roscpp hrov_msgs hrov_common hrov_control std_msgs std_srvs sensor_msgs
  DEPENDS EIGEN3)

# hrov_common's own headers (angles.h, thruster_layout.h: ROS-free), without the include paths
# of its catkin dependencies.
find_path(HROV_COMMON_INCLUDE_DIR hrov_common/angles.h PATHS ${hrov_common_INCLUDE_DIRS} NO_DEFAULT_PATH)

include_directories(include ${HROV_COMMON_INCLUDE_DIR})
# The generated MAVLink headers (devel space, hrov_ardusub_mavlink/), by design outside the package.
#catkin_lint: ignore_once external_directory
include_directories(SYSTEM "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}")
# ROS-free core: built without catkin's include paths and linked with --no-undefined (issue 16,
# "enforce the split"). SYSTEM: the generated MAVLink library's own warnings are not ours.
add_library(${PROJECT_NAME}_core
  src/core/mavlink_url.cpp
  src/core/transport.cpp
  src/core/mavlink_link.cpp
  src/core/conversions.cpp
  src/core/thruster_pwm.cpp
  src/core/param_switch.cpp
  src/core/vehicle_interface.cpp
  src/core/dvl_a50.cpp)
add_dependencies(${PROJECT_NAME}_core ${PROJECT_NAME}_mavlink_headers)
target_link_libraries(${PROJECT_NAME}_core JsonCpp::JsonCpp)
target_link_options(${PROJECT_NAME}_core PRIVATE -Wl,--no-undefined)

# ROS layer. The parameter reading of both nodes (src/ros/node_options.cpp) is shared with
# test/config_files_test.cpp.
add_library(${PROJECT_NAME}_options STATIC src/ros/node_options.cpp)
target_include_directories(${PROJECT_NAME}_options PUBLIC src/ros)
target_include_directories(${PROJECT_NAME}_options SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_options ${catkin_EXPORTED_TARGETS})
add_executable(ardusub_node src/ros/ardusub_node.cpp)
target_include_directories(ardusub_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(ardusub_node ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(ardusub_node ${catkin_EXPORTED_TARGETS})
add_executable(dvl_node src/ros/dvl_node.cpp)
target_include_directories(dvl_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(dvl_node ${PROJECT_NAME}_options ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(dvl_node ${catkin_EXPORTED_TARGETS})

# The ArduSub peer on the same generated library: the loopback tests' vehicle, and a bench
# dry run of the node without a vehicle (rosrun hrov_ardusub fake_ardusub tcpin:127.0.0.1:5760).
add_library(${PROJECT_NAME}_fake_ardusub STATIC test/fake_ardusub.cpp)
target_link_libraries(${PROJECT_NAME}_fake_ardusub ${PROJECT_NAME}_core)
add_executable(fake_ardusub test/fake_ardusub_main.cpp)
target_link_libraries(fake_ardusub ${PROJECT_NAME}_fake_ardusub)

install(TARGETS ${PROJECT_NAME}_core ardusub_node dvl_node fake_ardusub
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/sitl_check.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The generated headers live in the devel space by design (never in the source tree).
#catkin_lint: ignore_once external_directory
install(DIRECTORY ${HROV_MAVLINK_INCLUDE_DIR} DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})


if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/core_test.cpp)
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_loopback_test test/loopback_test.cpp)
  # hrov_control's allocation gives the known wrenches' RPMs.
  target_include_directories(${PROJECT_NAME}_loopback_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_loopback_test ${PROJECT_NAME}_fake_ardusub ${PROJECT_NAME}_core
                        ${catkin_LIBRARIES} gtest_main)
  # Every shipped YAML (and the nodes' parameters in launch/vehicle.launch) through the readers
  # the nodes run; typo keys refused.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_ARDUSUB_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_include_directories(${PROJECT_NAME}_config_files_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_config_files_test ${PROJECT_NAME}_options ${PROJECT_NAME}_core
                        ${catkin_LIBRARIES})
  catkin_add_gtest(${PROJECT_NAME}_dvl_test test/dvl_test.cpp)
  target_link_libraries(${PROJECT_NAME}_dvl_test ${PROJECT_NAME}_core gtest_main)
  target_compile_definitions(${PROJECT_NAME}_dvl_test PRIVATE HROV_ARDUSUB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  find_package(rostest REQUIRED)
  add_rostest(test/ardusub_node.test DEPENDENCIES ardusub_node fake_ardusub)
  add_rostest(test/dvl_node.test DEPENDENCIES dvl_node)
endif()

# Every launch file is checked by roslaunch (issue 16).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/vehicle.launch)
endif()
