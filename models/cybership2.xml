<!--
  CyberShip II, the 1:70 model of a supply ship (Skjetne, Smogeli, Fossen 2004), in the plane:
  the seed's Sec. 2.5.2 surface ship.

  Generalized coordinates q = (x, y, psi): slide x and slide y along the earth-fixed axes, then
  hinge z (the slides come first, so they are not rotated by the heading). The body carries the
  rigid-body mass and yaw inertia only (m = 23.8 kg, Iz = 1.76 kg m^2, centre of mass on the yaw
  axis, so MuJoCo's mass matrix is diag(m, m, Iz) and its bias forces vanish); the added mass,
  the centre-of-gravity coupling, Coriolis and damping of the seed's model come from
  mjsync.plants.cybership2 as generalized forces, so that MuJoCo's acceleration is the model's.

  The hull is drawn 1.255 m long and 0.29 m wide (the model ship's length and beam). Geoms never
  collide (contype = conaffinity = 0) unless a scenario sets plant.contacts: true, which enables
  the two hull geoms.

  Element names the code relies on: body hull; joints x, y, psi; actuators Fx, Fy, Mz (motors,
  gear 1: ctrl is the earth-fixed generalized force u' of (2-40), N and N m); geoms hull_aft,
  hull_bow.
-->
<mujoco model="cybership2">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint limited="false" armature="0" damping="0"/>
    <motor ctrllimited="false" gear="1"/>
  </default>
  <worldbody>
    <body name="hull" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="psi" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="23.8" diaginertia="0.176 1.76 1.76"/>
      <geom name="hull_aft" type="box" size="0.4275 0.145 0.05" pos="-0.2 0 0" rgba="0.75 0.2 0.15 1"/>
      <geom name="hull_bow" type="ellipsoid" size="0.4 0.145 0.05" pos="0.2275 0 0" rgba="0.75 0.2 0.15 1"/>
      <geom name="deck" type="box" size="0.38 0.12 0.012" pos="-0.1 0 0.055" rgba="0.92 0.92 0.88 1"/>
      <geom name="bridge" type="box" size="0.09 0.1 0.05" pos="0.22 0 0.115" rgba="0.95 0.95 0.95 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="Fx" joint="x"/>
    <motor name="Fy" joint="y"/>
    <motor name="Mz" joint="psi"/>
  </actuator>
</mujoco>
