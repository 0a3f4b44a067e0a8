<!--
  The agent of the seed's Chapter 5 simulation (Klotz 2015, Sec. 5.6, the instance of (5-1)):
  x'' = C_kappa(x, x') x' - diag(v1, v2) x' + u, two coordinates of unit inertia.

  A unit mass sliding in the horizontal plane on two orthogonal slides x1 (along world x) and
  x2 (along world y): MuJoCo's mass matrix is the 2 x 2 identity. The slides' damping is the
  seed's v1, v2 (written per agent by mjsync.plants.unit_coriolis, which also adds the kappa
  terms as generalized forces before every physics step). The plane is horizontal, so gravity
  exerts nothing along the slides; no armature, no friction; the geoms never collide.

  Element names the code relies on: body point; joints x1, x2; actuators u1, u2 (motors, gear
  1: ctrl is the generalized force).
-->
<mujoco model="unit_coriolis">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0">
      <geom name="origin" type="cylinder" size="0.06 0.01" pos="0 0 -0.1" rgba="0.3 0.3 0.35 1"/>
      <body name="point" pos="0 0 0">
        <joint name="x1" type="slide" axis="1 0 0" limited="false" damping="1" armature="0"/>
        <joint name="x2" type="slide" axis="0 1 0" limited="false" damping="1" armature="0"/>
        <inertial pos="0 0 0" mass="1.0" diaginertia="0.01 0.01 0.01"/>
        <geom name="puck" type="cylinder" size="0.12 0.05" rgba="0.2 0.5 0.85 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="u1" joint="x1" ctrllimited="false" gear="1"/>
    <motor name="u2" joint="x2" ctrllimited="false" gear="1"/>
  </actuator>
</mujoco>
