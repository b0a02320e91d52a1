# ROS layer of hrov_comms (nodelets), included from CMakeLists.txt.
add_library(${PROJECT_NAME}_nodelets
  src/ros/acoustic_gateways.cpp
  src/ros/gateway_params.cpp
  src/ros/msg_conversion.cpp
  src/ros/acoustic_link_nodelet.cpp
  src/ros/gateway_nodelets.cpp
  src/ros/wired_link_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core hrov_common_ros ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/acoustic_waypoint.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  add_rostest(test/acoustic_console.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  # The gateway policies on the ROS-free core (no ROS include path, no master).
  catkin_add_gtest(${PROJECT_NAME}_gateway_core_test test/gateway_flags_test.cpp test/gateway_core_test.cpp
    test/test_main.cpp)
  target_link_libraries(${PROJECT_NAME}_gateway_core_test ${PROJECT_NAME}_core)
  target_compile_definitions(${PROJECT_NAME}_gateway_core_test PRIVATE
    HROV_COMMS_GATEWAY_SCHEMA_FILE="${PROJECT_SOURCE_DIR}/config/gateway_schema.yaml"
    HROV_COMMS_VQ_CODEBOOK_FILE="${PROJECT_SOURCE_DIR}/config/vq_codebook.bin")
  # The ROS layer without a master: message conversion and every shipped configuration file.
  catkin_add_gtest(${PROJECT_NAME}_ros_layer_test test/msg_conversion_test.cpp test/config_files_test.cpp
    test/test_main.cpp)
  target_include_directories(${PROJECT_NAME}_ros_layer_test PRIVATE src/ros)
  target_include_directories(${PROJECT_NAME}_ros_layer_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_ros_layer_test ${PROJECT_NAME}_nodelets)
  target_compile_definitions(${PROJECT_NAME}_ros_layer_test PRIVATE
    HROV_COMMS_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    HROV_BRINGUP_CONFIG_DIR="${PROJECT_SOURCE_DIR}/../hrov_bringup/config")
endif()
