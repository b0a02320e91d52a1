<?xml version="1.0"?>
<!-- Replays a run's bag into RViz (hrov_bringup/rviz/hrov.rviz): the bag holds /tf,
     /tf_static, the odometry and every display topic (sim.launch record_topics; checked by
     tests/scenarios/test_under_ice.py), viz_relay rebuilds /viz/trajectory and /viz/target
     from the recorded ground truth and task status. Needs a display.

       roslaunch hrov_bringup view_bag.launch bag:=$(pwd)/runs/demo/run.bag rate:=4 -->
<launch>
  <arg name="bag" doc="absolute path of the run's bag"/>
  <arg name="rate" default="1.0" doc="rosbag play rate factor"/>
  <arg name="rviz" default="true" doc="start RViz (false: the player and relay only)"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" output="screen" required="true" args="--clock -d 1 --rate $(arg rate) $(arg bag)"/>
  <node pkg="hrov_operator" type="viz_relay" name="viz_relay"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find hrov_bringup)/rviz/hrov.rviz"/>
</launch>
