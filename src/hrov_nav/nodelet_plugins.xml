<library path="lib/libhrov_nav_nodelets">
  <class name="hrov_nav/NavNodelet" type="hrov_nav::NavNodelet" base_class_type="nodelet::Nodelet">
    <description>Navigation filter fusing DVL, AHRS, depth and USBL.</description>
  </class>
</library>
