<library path="lib/libhrov_control_nodelets">
  <class name="hrov_control/ControlNodelet" type="hrov_control::ControlNodelet" base_class_type="nodelet::Nodelet">
    <description>Outer loops, inner loops and thrust allocation.</description>
  </class>
</library>
