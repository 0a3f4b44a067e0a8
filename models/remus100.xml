<!--
  REMUS 100 autonomous underwater vehicle (Prestero 2001), the seed's Sec. 3.4 follower.

  Generalized coordinates q = (x, y, z, phi, theta, psi) in the north-east-down frame of marine
  craft: the body hangs in a frame turned by pi about x (so its x, y, z are north, east, down
  while MuJoCo's world is z-up), then slides x, y, z, then hinges psi (about z), theta (about the
  turned y) and phi (about the turned x): the body's rotation is Rz(psi) Ry(theta) Rx(phi), the
  zyx Euler angles of the seed's model. The origin is the centre of buoyancy; the body carries the
  rigid body only (m = 30.51 kg, centre of mass 0.0196 m below the origin); added mass, Coriolis,
  drag, weight and buoyancy come from mjsync.plants.remus100 as generalized forces (MuJoCo's
  gravity is off for this plant), so that MuJoCo's acceleration is the model's.

  The hull is drawn 1.33 m long (tail tip -0.73 m, nose tip 0.60 m) with a 0.191 m diameter. Geoms never collide unless a scenario
  sets plant.contacts: true (hull geoms hull, nose, tail).

  Element names the code relies on: body hull; joints x, y, z, phi, theta, psi; actuators
  Fx, Fy, Fz, Mphi, Mtheta, Mpsi (motors, gear 1: ctrl is the generalized force of each
  coordinate); geoms hull, nose, tail.
-->
<mujoco model="remus100">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint limited="false" armature="0" damping="0"/>
    <motor ctrllimited="false" gear="1"/>
  </default>
  <worldbody>
    <frame quat="0 1 0 0">
      <body name="hull" pos="0 0 0">
        <joint name="x" type="slide" axis="1 0 0"/>
        <joint name="y" type="slide" axis="0 1 0"/>
        <joint name="z" type="slide" axis="0 0 1"/>
        <joint name="psi" type="hinge" axis="0 0 1"/>
        <joint name="theta" type="hinge" axis="0 1 0"/>
        <joint name="phi" type="hinge" axis="1 0 0"/>
        <inertial pos="0 0 0.0196" mass="30.51" diaginertia="0.1653 3.4383 3.45"/>
        <geom name="hull" type="cylinder" size="0.0955 0.45" euler="0 1.5708 0" rgba="0.9 0.75 0.1 1"/>
        <geom name="nose" type="ellipsoid" size="0.15 0.0955 0.0955" pos="0.45 0 0" rgba="0.9 0.75 0.1 1"/>
        <geom name="tail" type="ellipsoid" size="0.28 0.0955 0.0955" pos="-0.45 0 0" rgba="0.25 0.25 0.28 1"/>
        <geom name="fin_v" type="box" size="0.05 0.004 0.14" pos="-0.62 0 0" rgba="0.2 0.2 0.22 1"/>
        <geom name="fin_h" type="box" size="0.05 0.14 0.004" pos="-0.62 0 0" rgba="0.2 0.2 0.22 1"/>
      </body>
    </frame>
  </worldbody>
  <actuator>
    <motor name="Fx" joint="x"/>
    <motor name="Fy" joint="y"/>
    <motor name="Fz" joint="z"/>
    <motor name="Mphi" joint="phi"/>
    <motor name="Mtheta" joint="theta"/>
    <motor name="Mpsi" joint="psi"/>
  </actuator>
</mujoco>
