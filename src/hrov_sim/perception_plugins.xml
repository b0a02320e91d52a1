<library path="lib/libhrov_sim_perception_nodelets">
  <class name="hrov_sim/PerceptionNodelet" type="hrov_sim::PerceptionNodelet" base_class_type="nodelet::Nodelet">
    <description>Forward-looking sonar (raw + display fan) and bow camera rendered from the world at simulation time, true-obstacle markers; lockstep participant "perception".</description>
  </class>
</library>
