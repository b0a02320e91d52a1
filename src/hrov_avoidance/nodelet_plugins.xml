<library path="lib/libhrov_avoidance_nodelets">
  <class name="hrov_avoidance/AvoidanceNodelet" type="hrov_avoidance::AvoidanceNodelet" base_class_type="nodelet::Nodelet">
    <description>Obstacle avoidance (BK-product fuzzy, reactive potential field, gradual manoeuvre, emergency; thesis 6.3) publishing /hrov/refs/avoidance and /hrov/avoidance/status.</description>
  </class>
</library>
