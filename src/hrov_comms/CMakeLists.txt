cmake_minimum_required(VERSION 3.16)
project(hrov_comms)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib hrov_msgs hrov_common hrov_fsm std_msgs sensor_msgs geometry_msgs nav_msgs rosgraph_msgs)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS roscpp nodelet pluginlib hrov_msgs hrov_common hrov_fsm std_msgs sensor_msgs geometry_msgs nav_msgs rosgraph_msgs
  DEPENDS OPENSSL OpenCV YAML_CPP
)

# Debian's yaml-cpp config exports the target name but not always YAML_CPP_LIBRARIES.
if(NOT YAML_CPP_LIBRARIES)
  set(YAML_CPP_LIBRARIES yaml-cpp)
endif()

# The core is ROS-free and built without catkin's include paths (issue 16): its include path is
# its own headers, hrov_common's (through the hrov_common_core target) and the directory of
# hrov_fsm's own headers (hrov_fsm_INCLUDE_DIRS also holds its dependencies', roscpp and the
# messages among them), plus the SYSTEM third-party ones. A core file that includes a message
# header does not build.
find_path(HROV_FSM_OWN_INCLUDE_DIR hrov_fsm/mode_machine.h PATHS ${hrov_fsm_INCLUDE_DIRS} NO_DEFAULT_PATH)
# Third-party headers (not catkin's), for the core and everything built on it.
include_directories(SYSTEM ${YAML_CPP_INCLUDE_DIR} ${OPENSSL_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

add_library(${PROJECT_NAME}_core
  src/core/gateway.cpp
  src/core/frame_schedule.cpp
  src/core/image_fitter.cpp
  src/core/at_modem.cpp
  src/core/bit_io.cpp
  src/core/crypto.cpp
  src/core/field_codec.cpp
  src/core/fragment.cpp
  src/core/frame.cpp
  src/core/message_json.cpp
  src/core/modem_emulator.cpp
  src/core/schema.cpp
  src/core/shipped_file.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${HROV_FSM_OWN_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core hrov_common_core hrov_fsm_core ${YAML_CPP_LIBRARIES} OpenSSL::Crypto)
# The exact VQ search compares float distances computed at several sites: no fused multiply-add
# (gcc contracts by default on e.g. aarch64) so that every site rounds the same way.
target_compile_options(${PROJECT_NAME}_core PRIVATE -ffp-contract=off)
target_compile_definitions(${PROJECT_NAME}_core PRIVATE
  HROV_COMMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HROV_COMMS_INSTALL_SHARE_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}")

add_executable(hrov_codec src/tools/hrov_codec.cpp)
target_link_libraries(hrov_codec ${PROJECT_NAME}_core)

add_executable(codec_bench src/tools/codec_bench.cpp)
target_link_libraries(codec_bench ${PROJECT_NAME}_core)

# Modem emulator as its own process (two ROS masters joined only by the modems, thesis 7.2).
add_executable(modem_emulator src/tools/modem_emulator.cpp)
target_link_libraries(modem_emulator ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

# Image codecs of the virtual tether (thesis 4.2): VQ sonar and DEBT-style camera codec.
target_sources(${PROJECT_NAME}_core PRIVATE
  src/core/vq_fan.cpp
  src/core/vq_codebook.cpp
  src/core/vq_codec.cpp
  src/core/debt_codec.cpp
  src/core/debt_synthetic.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBS})

foreach(tool vq_codec build_vq_codebook debt_codec image_codec_bench)
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} ${PROJECT_NAME}_core ${OpenCV_LIBS})
endforeach()
install(TARGETS build_vq_codebook debt_codec image_codec_bench vq_codec
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/compare_debt_openjpeg.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS codec_bench hrov_codec modem_emulator
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_codec_test
    test/bit_io_test.cpp
    test/schema_test.cpp
    test/field_codec_test.cpp
    test/frame_test.cpp
    test/fragment_test.cpp
    test/fuzz_test.cpp
    test/message_json_test.cpp
    test/tool_test.cpp
    test/test_main.cpp)
  if(TARGET ${PROJECT_NAME}_codec_test)
    target_link_libraries(${PROJECT_NAME}_codec_test ${PROJECT_NAME}_core)
    target_compile_definitions(${PROJECT_NAME}_codec_test PRIVATE
      HROV_COMMS_SCHEMA_FILE="${PROJECT_SOURCE_DIR}/config/schema.yaml"
      HROV_CODEC_EXE="$<TARGET_FILE:hrov_codec>")
    add_dependencies(${PROJECT_NAME}_codec_test hrov_codec)
  endif()

  catkin_add_gtest(${PROJECT_NAME}_image_test
    test/vq_codec_test.cpp
    test/debt_codec_test.cpp
    test/image_tool_test.cpp
    test/test_main.cpp)
  if(TARGET ${PROJECT_NAME}_image_test)
    target_link_libraries(${PROJECT_NAME}_image_test ${PROJECT_NAME}_core ${OpenCV_LIBS})
    target_compile_definitions(${PROJECT_NAME}_image_test PRIVATE
      HROV_COMMS_VQ_CODEBOOK_FILE="${PROJECT_SOURCE_DIR}/config/vq_codebook.bin"
      HROV_VQ_CODEC_EXE="$<TARGET_FILE:vq_codec>"
      HROV_DEBT_CODEC_EXE="$<TARGET_FILE:debt_codec>")
    add_dependencies(${PROJECT_NAME}_image_test vq_codec debt_codec)
  endif()
endif()

if(CATKIN_ENABLE_TESTING)
  # Acoustic modem emulator and AT command link (thesis 4.1).
  catkin_add_gtest(${PROJECT_NAME}_modem_test test/modem_test.cpp test/at_conformance_test.cpp test/test_main.cpp)
  if(TARGET ${PROJECT_NAME}_modem_test)
    target_link_libraries(${PROJECT_NAME}_modem_test ${PROJECT_NAME}_core)
  endif()
endif()

# ROS layer (nodelets) kept in its own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake_ros.cmake)

# Every launch file is checked by roslaunch (issue 16).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/acoustic.launch)
  roslaunch_add_file_check(launch/modem_emulator.launch topside_port:=4001 vehicle_port:=4002)
  roslaunch_add_file_check(launch/topside_master.launch modem_port:=4001)
  roslaunch_add_file_check(launch/vehicle_master.launch modem_port:=4002)
endif()
