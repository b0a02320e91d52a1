# Perception part of hrov_sim: worlds (meshes, moving obstacles, seabed grid), ray casting,
# forward-looking sonar simulator, camera simulator, their tools and tests.
# Included from CMakeLists.txt after hrov_sim_core and the nodelets are defined.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)

target_sources(${PROJECT_NAME}_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/mesh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/raycast.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/sonar_sim.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/camera_sim.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/camera_sim_reference.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/core/camera_sim_previous.cpp)
# The sonar and camera headers include OpenCV's: the imported OpenCV targets carry their include
# path to everything that links the core (tools, tests, nodelets).
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBS} Threads::Threads)

foreach(tool render_sonar render_camera sonar_bench camera_bench world_distance)
  add_executable(${tool} ${CMAKE_CURRENT_LIST_DIR}/../src/tools/${tool}.cpp)
  target_link_libraries(${tool} ${PROJECT_NAME}_core ${OpenCV_LIBS})
  install(TARGETS ${tool} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_perception_test
    ${CMAKE_CURRENT_LIST_DIR}/../test/sonar_world_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/../test/sonar_sim_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/../test/sonar_camera_test.cpp)
  target_link_libraries(${PROJECT_NAME}_perception_test ${PROJECT_NAME}_core ${OpenCV_LIBS} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_perception_test PRIVATE
    HROV_SIM_WORLDS_DIR="${CMAKE_CURRENT_LIST_DIR}/../worlds")
endif()
foreach(tool sonar_bench camera_bench)
  target_compile_definitions(${tool} PRIVATE HROV_SIM_WORLDS_DIR="${CMAKE_CURRENT_LIST_DIR}/../worlds")
endforeach()

# ROS layer of the perception simulators (hrov_sim/PerceptionNodelet, perception_plugins.xml).
# visualization_msgs and tf2_msgs come with the catkin components of CMakeLists.txt.
add_library(${PROJECT_NAME}_perception_nodelets ${CMAKE_CURRENT_LIST_DIR}/../src/ros/perception_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_perception_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_perception_nodelets ${PROJECT_NAME}_ros_options ${PROJECT_NAME}_core
  ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(${PROJECT_NAME}_perception_nodelets ${catkin_EXPORTED_TARGETS})
install(TARGETS ${PROJECT_NAME}_perception_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES ${CMAKE_CURRENT_LIST_DIR}/../perception_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
