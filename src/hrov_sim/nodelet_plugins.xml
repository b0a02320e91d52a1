<library path="lib/libhrov_sim_nodelets">
  <class name="hrov_sim/SimNodelet" type="hrov_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>BlueROV2 Heavy simulator owning /clock (lockstep with the thruster commands).</description>
  </class>
</library>
