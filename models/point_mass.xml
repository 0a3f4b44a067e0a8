<!--
  A point mass on a frictionless horizontal rail: the double integrator m q'' = u of the seed's
  Sec. 4.2.2 (Klotz 2015), one slide joint per coordinate (here one, along x).

  The mass is a placeholder; mjsync.plants.point_mass writes each agent's m (kg). The slide is
  horizontal, so gravity exerts no force along it; no damping, no armature, no friction, and the
  geoms never collide (contype = conaffinity = 0).

  Element names the code relies on: body mass; joint x; actuator u (a motor, gear 1: ctrl is
  the force in N).
-->
<mujoco model="point_mass">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0">
      <geom name="origin" type="cylinder" size="0.05 0.01" pos="0 0 -0.12" rgba="0.3 0.3 0.35 1"/>
      <body name="mass" pos="0 0 0">
        <joint name="x" type="slide" axis="1 0 0" limited="false" damping="0" armature="0"/>
        <inertial pos="0 0 0" mass="1.0" diaginertia="0.01 0.01 0.01"/>
        <geom name="block" type="box" size="0.1 0.1 0.1" rgba="0.2 0.5 0.85 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="u" joint="x" ctrllimited="false" gear="1"/>
  </actuator>
</mujoco>
