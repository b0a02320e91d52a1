<library path="lib/libhrov_bringup_nodelets">
  <class name="hrov_bringup/RecorderNodelet" type="hrov_bringup::RecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Lossless in-process bag recorder for scenario runs.</description>
  </class>
</library>
