<library path="lib/libhrov_fsm_nodelets">
  <class name="hrov_fsm/FsmNodelet" type="hrov_fsm::FsmNodelet" base_class_type="nodelet::Nodelet">
    <description>Operational-mode state machine, stop-and-ask alerts and the logbook.</description>
  </class>
  <class name="hrov_fsm/RefSelNodelet" type="hrov_fsm::RefSelNodelet" base_class_type="nodelet::Nodelet">
    <description>References selection between mission, joystick, avoidance and stop (Fig. 7.1).</description>
  </class>
</library>
