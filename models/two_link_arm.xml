<!--
  Planar two-link arm of the seed's Sec. 2.4 (Klotz 2015, Table 2-1).

  Joint axes are vertical (z) so gravity exerts no joint torque (G = 0), as in the seed's model.
  The masses, centre-of-mass offsets and inertias below are NOMINAL placeholders (robot 1);
  mjsync.plants.two_link_arm rewrites them per agent from the seed's (p1, p2, p3, fd1, fd2)
  so that MuJoCo's mass matrix equals
      M(q) = [[p1 + 2 p3 c2, p2 + p3 c2], [p2 + p3 c2, p2]]
  and joint damping gives F = diag(fd1, fd2) q'. Visual geoms never collide
  (contype = conaffinity = 0): contacts are not part of the seed's model.

  Element names the code relies on: bodies base, link1, link2; joints q1, q2;
  actuators u1, u2 (motors, gear 1: ctrl is the joint torque in N m); site tip.
-->
<mujoco model="two_link_arm">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint type="hinge" axis="0 0 1" limited="false" armature="0"/>
    <motor ctrllimited="false" gear="1"/>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0">
      <geom name="pedestal" type="cylinder" size="0.06 0.05" pos="0 0 -0.05" rgba="0.3 0.3 0.35 1"/>
      <body name="link1" pos="0 0 0">
        <joint name="q1" damping="5.3"/>
        <inertial pos="0.25 0 0" mass="1.0" diaginertia="0.1 0.1 0.1"/>
        <geom name="link1_geom" type="capsule" fromto="0 0 0 0.5 0 0" size="0.03" rgba="0.2 0.5 0.85 1"/>
        <body name="link2" pos="0.5 0 0">
          <joint name="q2" damping="1.1"/>
          <inertial pos="0.2 0 0" mass="1.0" diaginertia="0.1 0.1 0.1"/>
          <geom name="link2_geom" type="capsule" fromto="0 0 0 0.4 0 0" size="0.025" rgba="0.9 0.55 0.15 1"/>
          <site name="tip" pos="0.4 0 0" size="0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="u1" joint="q1"/>
    <motor name="u2" joint="q2"/>
  </actuator>
</mujoco>
