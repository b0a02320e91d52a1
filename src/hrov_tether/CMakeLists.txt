cmake_minimum_required(VERSION 3.16)
project(hrov_tether)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS geometry_msgs hrov_common hrov_msgs hrov_sim nav_msgs nodelet pluginlib roscpp std_msgs
  std_srvs visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  CATKIN_DEPENDS geometry_msgs hrov_common hrov_msgs hrov_sim nav_msgs nodelet pluginlib roscpp std_msgs std_srvs visualization_msgs
  DEPENDS EIGEN3
)

# ROS-free core: Eigen + yaml-cpp + hrov_common's core headers only. Built without catkin's
# include paths, so a core file that includes a ROS header does not build (issue 16).
add_library(${PROJECT_NAME}_core
  src/core/ancf.cpp
  src/core/emergency_detector.cpp
  src/core/force_observer.cpp
  src/core/hydrodynamics.cpp
  src/core/tether_cable.cpp
  src/core/tether_config.cpp
  src/core/tether_params.cpp
  src/core/tether_supervisor.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
# Eigen reaches the users of the core through hrov_common_core's own (public) include path.
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core hrov_common_core yaml-cpp)

# Link-time optimisation inlines the element kernels into the step loop (about 2x faster).
include(CheckIPOSupported)
check_ipo_supported(RESULT HROV_TETHER_IPO OUTPUT HROV_TETHER_IPO_MSG)
if(HROV_TETHER_IPO)
  set_property(TARGET ${PROJECT_NAME}_core PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
# Allow inlining of the library's own exported kernels inside the library (no PLT calls).
# -fno-math-errno (std::sqrt is the plain instruction, no errno path) and -fno-trapping-math
# (operations may be evaluated speculatively; we never use floating-point traps) let the compiler
# if-convert and vectorise the batched drag law (dragForceBatch). Neither changes any result:
# values stay the IEEE ones (no -ffast-math reassociation).
target_compile_options(${PROJECT_NAME}_core PRIVATE -fno-semantic-interposition -fno-math-errno -fno-trapping-math)

# ROS layer: the tether nodelet and the sensorless force observer (exported in nodelet_plugins.xml);
# the observer uses the vehicle model and thruster model of hrov_sim's core (thesis chapter 2).
# Their parameters (hrov::ParamLoader) are read by ${PROJECT_NAME}_ros, shared with config_files_test;
# it also holds the message <-> TetherSupervisor conversions (msg_conversion, own gtest).
add_library(${PROJECT_NAME}_ros src/ros/nodelet_options.cpp src/ros/msg_conversion.cpp)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})
add_library(${PROJECT_NAME}_nodelets src/ros/tether_nodelet.cpp src/ros/force_observer_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})

add_executable(tether_static src/tools/tether_static.cpp)
target_link_libraries(tether_static ${PROJECT_NAME}_core)
add_executable(tether_bench src/tools/tether_bench.cpp)
target_link_libraries(tether_bench ${PROJECT_NAME}_core)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS tether_bench tether_static
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/tether_effect_compare scripts/moordyn_compare.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  foreach(t ancf hydrodynamics emergency_detector force_observer tether_static tether_dynamics params config
      tether_supervisor)
    catkin_add_gtest(${PROJECT_NAME}_${t}_test test/${t}_test.cpp)
    target_link_libraries(${PROJECT_NAME}_${t}_test ${PROJECT_NAME}_core gtest_main)
  endforeach()
  # The observer on the vehicle's models (hrov_sim_core, hrov_common_core via catkin_LIBRARIES).
  catkin_add_gtest(${PROJECT_NAME}_vehicle_force_observer_test test/vehicle_force_observer_test.cpp)
  target_include_directories(${PROJECT_NAME}_vehicle_force_observer_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_vehicle_force_observer_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)
  # Every shipped YAML through the nodelets' own parameter readers (hrov::ParamLoader), plus typos.
  catkin_add_gtest(${PROJECT_NAME}_config_files_test test/config_files_test.cpp)
  target_include_directories(${PROJECT_NAME}_config_files_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_config_files_test ${PROJECT_NAME}_ros gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_msg_conversion_test test/msg_conversion_test.cpp)
  target_include_directories(${PROJECT_NAME}_msg_conversion_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_msg_conversion_test ${PROJECT_NAME}_ros ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_files_test PRIVATE
    HROV_TETHER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
    HROV_SIM_WORLDS_DIR="${hrov_sim_SOURCE_PREFIX}/worlds")
  # A weakened thruster from the same residual (issue 19), closed loop on the simulator's pieces.
  catkin_add_gtest(${PROJECT_NAME}_thruster_residual_test test/thruster_residual_test.cpp)
  target_link_libraries(${PROJECT_NAME}_thruster_residual_test ${PROJECT_NAME}_core ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_config_test PRIVATE
    HROV_TETHER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_compile_definitions(${PROJECT_NAME}_tether_supervisor_test PRIVATE
    HROV_TETHER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  find_package(rostest REQUIRED)
  add_rostest(test/tether_coupling.test)
endif()

# Every launch file is checked by roslaunch (issue 16).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/tether.launch)
  roslaunch_add_file_check(launch/force_observer.launch)
endif()
