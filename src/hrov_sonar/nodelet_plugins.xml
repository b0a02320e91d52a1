<library path="lib/libhrov_sonar_nodelets">
  <class name="hrov_sonar/DetectionNodelet" type="hrov_sonar::DetectionNodelet" base_class_type="nodelet::Nodelet">
    <description>Sonar obstacle detection (improved Otsu, thesis 6.2) with localisation from the navigation state and the OctoMap of obstacles.</description>
  </class>
</library>
