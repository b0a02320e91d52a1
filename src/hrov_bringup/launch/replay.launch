<?xml version="1.0"?>
<!-- Replays a recorded bag (sonar raw images + navigation + task / mode / tick topics) through
     the obstacle detection (hrov_sonar/DetectionNodelet, with its OctoMap) and the avoidance
     (hrov_avoidance/AvoidanceNodelet) in one nodelet manager, on simulated time from the bag
     (rosbag play - -clock). Used by tests/rosbag/test_rosbag_replay.py (see tests/rosbag/README.md).

       roslaunch hrov_bringup replay.launch bag:=$(pwd)/tests/rosbag/data/avoid_waypoint.bag

     Free play (default): the bag is played at `rate`; the detections and decisions depend on
     the machine keeping up. Deterministic (the regression test):
     pause_topics:=/regression/live/sonar_obstacles wait_for_subscribers:=true required:=false,
     and a stepper (tests/rosbag/replay.py) resumes the player (/player/pause_playback,
     std_srvs/SetBool false) once the detection has published the obstacles and cloud of the
     image just played. The player pauses before publishing a message of a pause topic; the
     live detection output follows its image in the bag and precedes the next tick. The player
     starts once every played topic has a subscriber: the stepper subscribes to the live-output
     topics last, when everything else is connected. use_sim_time:=false there (rosbag 1.15's
     - -pause start cannot be resumed through the service: measured, it stays paused).
     No lockstep participants: nothing waits for /sim/step_ack. -->
<launch>
  <arg name="bag" doc="absolute path of the bag to play"/>
  <arg name="rate" default="1.0" doc="rosbag play rate factor"/>
  <arg name="wait_for_subscribers" default="false" doc="play only once every played topic has a subscriber"/>
  <arg name="use_sim_time" default="true" doc="nodes on the bag's /clock (false for the stepped replay, see below)"/>
  <arg name="pause_topics" default="" doc="space-separated topics the player pauses before (stepped replay)"/>
  <arg name="topics" default="/hrov/nav/state /hrov/sonar/raw /hrov/control/task_status /hrov/mode /hrov/thrusters/command /hrov/alerts /hrov/alert_response /hrov/avoidance/enable /regression/live/sonar_obstacles /regression/live/avoidance_status"
       doc="topics of the bag that are played (/regression/live/*: what the live run's detection and avoidance published)"/>
  <arg name="detection_config" default="$(find hrov_sonar)/config/sonar_detection_sim.yaml"/>
  <arg name="avoidance_config" default="$(find hrov_avoidance)/config/avoidance.yaml"/>
  <arg name="required" default="true" doc="the launch ends when the player has played the bag (false: the stepper ends it once every output is in)"/>

  <!-- Simulated time from the bag's /clock. The stepped replay sets it false: rosbag 1.15's
       player on simulated time does not leave a pause through its service (measured: it stays
       paused at the first message). The nodelets' outputs depend only on the header stamps
       of their inputs (the avoidance decides on the thruster command's stamp, the detection
       on the image's), not on /clock. -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="nodelet" type="nodelet" name="replay_manager" args="manager" output="screen">
    <param name="num_worker_threads" value="2"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="sonar_detection" args="load hrov_sonar/DetectionNodelet replay_manager" output="screen">
    <rosparam command="load" file="$(find hrov_sonar)/config/detection_node.yaml"/>
    <param name="config_file" value="$(arg detection_config)"/>
    <param name="lockstep_participant" value=""/>
  </node>

  <node pkg="nodelet" type="nodelet" name="avoidance" args="load hrov_avoidance/AvoidanceNodelet replay_manager" output="screen">
    <rosparam command="load" file="$(find hrov_avoidance)/config/avoidance_node.yaml"/>
    <param name="config_file" value="$(arg avoidance_config)"/>
    <param name="lockstep_participant" value=""/>
  </node>

  <arg name="wait_opt" value="$(eval '--wait-for-subscribers' if wait_for_subscribers else '')"/>
  <arg name="pause_topics_opt" value="$(eval '--pause-topics ' + pause_topics if pause_topics.strip() else '')"/>
  <node pkg="rosbag" type="play" name="player" output="screen" required="$(arg required)"
        args="--clock -d 0 --rate $(arg rate) $(arg wait_opt) $(arg pause_topics_opt) --bags $(arg bag) --topics $(arg topics)"/>
</launch>
