<library path="lib/libhrov_common_nodelets">
  <class name="hrov_common/OnSharedThread" type="hrov::OnSharedThreadNodelet" base_class_type="nodelet::Nodelet">
    <description>Loads the nodelet type given as its first argument under its own name, with that nodelet's callbacks on the manager's one shared callback thread (the lockstep chain without thread hand-offs).</description>
  </class>
</library>
