<library path="lib/libhrov_comms_nodelets">
  <class name="hrov_comms/WiredLinkNodelet" type="hrov_comms::WiredLinkNodelet" base_class_type="nodelet::Nodelet">
    <description>Wired tether link relaying /topside and /hrov topics while the cable is connected.</description>
  </class>
  <class name="hrov_comms/AcousticLinkNodelet" type="hrov_comms::AcousticLinkNodelet" base_class_type="nodelet::Nodelet">
    <description>Acoustic virtual tether: S2C modem emulator with the vehicle and topside gateways (lockstep participant acoustic).</description>
  </class>
  <class name="hrov_comms/VehicleGatewayNodelet" type="hrov_comms::VehicleGatewayNodelet" base_class_type="nodelet::Nodelet">
    <description>Vehicle gateway of the acoustic link on the vehicle's own ROS master, talking AT commands to its modem over TCP (two-master deployment).</description>
  </class>
  <class name="hrov_comms/TopsideGatewayNodelet" type="hrov_comms::TopsideGatewayNodelet" base_class_type="nodelet::Nodelet">
    <description>Topside gateway of the acoustic link on the ship's own ROS master, talking AT commands to its modem over TCP (two-master deployment).</description>
  </class>
</library>
