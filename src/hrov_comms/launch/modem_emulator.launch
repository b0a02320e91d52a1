<?xml version="1.0"?>
<!-- The S2C modem pair emulator as a process of its own (ROS-free, wall clock), one AT-command
     TCP server per modem end on 127.0.0.1, for the two-master deployment (vehicle_master.launch,
     topside_master.launch). The modem parameters are the `modem:` map of the config (default
     config/acoustic.yaml). Positions for the propagation delay: posted by the gateways
     (AT@HRPOS), else ship / vehicle below (N,E,D in metres, local NED). -->
<launch>
  <arg name="topside_port" doc="TCP port of the topside modem end (127.0.0.1)"/>
  <arg name="vehicle_port" doc="TCP port of the vehicle modem end (127.0.0.1)"/>
  <arg name="seed" default="1"/>
  <arg name="config" default="$(find hrov_comms)/config/acoustic.yaml" doc="YAML with a modem: map (path or config name)"/>
  <arg name="ship" default="0,0,0"/>
  <arg name="vehicle" default="0,0,0"/>
  <arg name="config_file" value="$(eval config if '/' in config else find('hrov_comms') + '/config/' + (config if config.endswith('.yaml') else config + '.yaml'))"/>
  <node pkg="hrov_comms" type="modem_emulator" name="modem_emulator" output="screen" required="true"
        args="--topside-port $(arg topside_port) --vehicle-port $(arg vehicle_port) --config $(arg config_file) --seed $(arg seed) --ship $(arg ship) --vehicle $(arg vehicle)"/>
</launch>
