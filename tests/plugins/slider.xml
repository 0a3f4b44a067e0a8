<!--
  A user's plant for the plugin tests: a block sliding along x with viscous damping, its own
  MJCF outside models/ (tests/plugins/kinds.py names it by absolute path).
  Element names the code relies on: body block; joint x; actuator u (gear 1, force in N).
-->
<mujoco model="slider">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <body name="base">
      <body name="block">
        <joint name="x" type="slide" axis="1 0 0" damping="0.5" armature="0"/>
        <inertial pos="0 0 0" mass="2.0" diaginertia="0.01 0.01 0.01"/>
        <geom name="box" type="box" size="0.1 0.1 0.1" rgba="0.8 0.5 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="u" joint="x" gear="1"/>
  </actuator>
</mujoco>
