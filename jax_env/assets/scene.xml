<!--
  GraspARL move-and-grasp scene: Franka Panda (published kinematics and inertial parameters,
  primitive collision geometry), an XY-yaw plate driven by velocity actuators, and one free
  object whose geoms are resized per episode (see jax_env/objects.py).

  Collision masks (contype/conaffinity bits):
    1 = object, 2 = environment (the plate; the floor is visual only), 4 = the hand and arm links
    that can touch the object (frictionless), 8 = the finger pads (with friction).
  Object collides with environment and robot; robot geoms collide with the object only;
  the plate never collides with the robot; arm links 0-4 carry visual geometry only. Of a can's
  side the pads meet only its spheres, the rest only its capsule (jax_env/objects.py says why).
-->
<mujoco model="grasparl_panda_plate">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" iterations="4" ls_iterations="4" integrator="implicitfast" cone="pyramidal">
    <flag eulerdamp="disable"/>
  </option>
  <!-- MJX reads this numeric (-1: every contact slot); jax_env sets it from env.max_contacts -->
  <custom>
    <numeric name="max_contact_points" data="-1"/>
  </custom>

  <default>
    <default class="panda">
      <joint armature="0.1" damping="1"/>
      <general dyntype="none" biastype="affine" gaintype="fixed"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" rgba="0.95 0.95 0.95 1"/>
      </default>
      <default class="link_collision">
        <!-- frictionless (condim 1, taking priority over the object's condim 3): these contacts only
             block and flag collisions, so one constraint row each instead of four -->
        <geom contype="4" conaffinity="1" group="3" rgba="0.9 0.9 0.9 1" condim="1" priority="1"/>
      </default>
      <default class="pad">
        <geom type="box" contype="8" conaffinity="0" group="3" rgba="0.2 0.2 0.2 1"
              friction="1.2 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001"/>
      </default>
    </default>
    <default class="object">
      <geom contype="1" conaffinity="14" friction="1.0 0.005 0.0001" rgba="0.8 0.3 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0.5 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- visual only: an object below the plate has fallen and ends the episode, so it needs no floor -->
    <geom name="floor" type="plane" pos="0 0 -0.2" size="2 2 0.05" contype="0" conaffinity="0" rgba="0.3 0.35 0.4 1"/>

    <!-- Franka Panda, base at the world origin; kinematics and inertials from Franka's published
         parameters (as in MuJoCo Menagerie's panda). -->
    <body name="link0" childclass="panda">
      <inertial mass="0.629769" pos="-0.041018 -0.00014 0.049974"
                fullinertia="0.00315 0.00388 0.004285 8.2904e-7 0.00015 8.2299e-6"/>
      <geom class="visual" type="capsule" fromto="-0.04 0 0.0 -0.01 0 0.14" size="0.06"/>
      <body name="link1" pos="0 0 0.333" gravcomp="1">
        <inertial mass="4.970684" pos="0.003875 0.002081 -0.04762"
                  fullinertia="0.70337 0.70661 0.0091170 -0.00013900 0.0067720 0.019169"/>
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom class="visual" type="capsule" fromto="0 0 -0.19 0 0 0" size="0.06"/>
        <body name="link2" quat="1 -1 0 0" gravcomp="1">
          <inertial mass="0.646926" pos="-0.003141 -0.02872 0.003495"
                    fullinertia="0.0079620 2.8110e-2 2.5995e-2 -3.925e-3 1.0254e-2 7.04e-4"/>
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 -0.2 0" size="0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0" gravcomp="1">
            <inertial mass="3.228604" pos="2.7518e-2 3.9252e-2 -6.6502e-2"
                      fullinertia="3.7242e-2 3.6155e-2 1.083e-2 -4.761e-3 -1.1396e-2 -1.2805e-2"/>
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom class="visual" type="capsule" fromto="0 0 -0.12 0 0 0" size="0.055"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0" gravcomp="1">
              <inertial mass="3.587895" pos="-5.317e-2 1.04419e-1 2.7454e-2"
                        fullinertia="2.5853e-2 1.9552e-2 2.8323e-2 7.796e-3 -1.332e-3 8.641e-3"/>
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom class="visual" type="capsule" fromto="-0.0825 0.0 0 -0.0825 0.12 0" size="0.055"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0" gravcomp="1">
                <inertial mass="1.225946" pos="-1.1953e-2 4.1065e-2 -3.8437e-2"
                          fullinertia="3.5549e-2 2.9474e-2 8.627e-3 -2.117e-3 -4.037e-3 2.29e-4"/>
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973"/>
                <geom name="link5_c" class="link_collision" type="capsule" fromto="0 0 -0.26 0 0 -0.09" size="0.055"/>
                <body name="link6" quat="1 1 0 0" gravcomp="1">
                  <inertial mass="1.666555" pos="6.0149e-2 -1.4117e-2 -1.0517e-2"
                            fullinertia="1.964e-3 4.354e-3 5.433e-3 1.09e-4 -1.158e-3 3.41e-4"/>
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525"/>
                  <geom name="link6_c" class="link_collision" type="capsule" fromto="0 0 -0.03 0.088 0 -0.03" size="0.05"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0" gravcomp="1">
                    <inertial mass="0.735522" pos="1.0517e-2 -4.252e-3 6.1597e-2"
                              fullinertia="1.2516e-2 1.0027e-2 4.815e-3 -4.28e-4 -1.196e-3 -7.41e-4"/>
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973"/>
                    <geom name="link7_c" class="link_collision" type="capsule" fromto="0 0 0.02 0 0 0.08" size="0.045"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834" gravcomp="1">
                      <inertial mass="0.73" pos="-0.01 0 0.03" diaginertia="0.001 0.0025 0.0017"/>
                      <geom name="hand_c" class="link_collision" type="box" pos="0 0 0.03" size="0.025 0.1 0.028"/>
                      <!-- tool centre point: midway between the finger pads -->
                      <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 1"/>
                      <body name="left_finger" pos="0 0 0.0584" gravcomp="1">
                        <inertial mass="0.015" pos="0 0 0" diaginertia="2.375e-6 2.375e-6 7.5e-7"/>
                        <joint name="finger_left" type="slide" axis="0 1 0" range="0 0.04" armature="0.1" damping="5"/>
                        <geom name="lf_pad" class="pad" pos="0 0.005 0.045" size="0.0095 0.005 0.0125"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1" gravcomp="1">
                        <inertial mass="0.015" pos="0 0 0" diaginertia="2.375e-6 2.375e-6 7.5e-7"/>
                        <joint name="finger_right" type="slide" axis="0 1 0" range="0 0.04" armature="0.1" damping="5"/>
                        <geom name="rf_pad" class="pad" pos="0 0.005 0.045" size="0.0095 0.005 0.0125"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- The mover's plate on an x-y-yaw stage, centred in the mover area. -->
    <body name="plate" pos="0.4 0 0">
      <joint name="plate_x" type="slide" axis="1 0 0" range="-0.15 0.15" damping="0.5"/>
      <joint name="plate_y" type="slide" axis="0 1 0" range="-0.45 0.45" damping="0.5"/>
      <joint name="plate_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
      <inertial mass="2.0" pos="0 0 0.01" diaginertia="0.0193 0.0193 0.0384"/>
      <geom name="plate" type="box" pos="0 0 0.01" size="0.12 0.12 0.01" contype="2" conaffinity="1"
            friction="0.8 0.005 0.0001" rgba="0.25 0.45 0.75 1"/>
    </body>

    <!-- The object: slots 0-2 are boxes, 3 a capsule, 4-6 spheres; jax_env/objects.py sets their sizes,
         poses and the body's mass and inertia for each of the six YCB objects. -->
    <body name="object" pos="0.4 0 0.061">
      <freejoint name="object"/>
      <inertial mass="0.37" pos="0 0 0" diaginertia="0.0005 0.0005 0.0005"/>
      <geom name="obj_box0" class="object" type="box" size="0.0485 0.025 0.041"/>
      <geom name="obj_box1" class="object" type="box" size="0.0005 0.0005 0.0005"/>
      <geom name="obj_box2" class="object" type="box" size="0.0005 0.0005 0.0005"/>
      <geom name="obj_cap" class="object" type="capsule" size="0.0005 0.0005" conaffinity="6"/>
      <geom name="obj_sphere0" class="object" type="sphere" size="0.0005" contype="0" conaffinity="8"/>
      <geom name="obj_sphere1" class="object" type="sphere" size="0.0005" contype="0" conaffinity="8"/>
      <geom name="obj_sphere2" class="object" type="sphere" size="0.0005" contype="0" conaffinity="8"/>
    </body>
  </worldbody>

  <actuator>
    <general class="panda" name="act1" joint="joint1" gainprm="4500" biasprm="0 -4500 -450" forcerange="-87 87" ctrlrange="-2.8973 2.8973"/>
    <general class="panda" name="act2" joint="joint2" gainprm="4500" biasprm="0 -4500 -450" forcerange="-87 87" ctrlrange="-1.7628 1.7628"/>
    <general class="panda" name="act3" joint="joint3" gainprm="3500" biasprm="0 -3500 -350" forcerange="-87 87" ctrlrange="-2.8973 2.8973"/>
    <general class="panda" name="act4" joint="joint4" gainprm="3500" biasprm="0 -3500 -350" forcerange="-87 87" ctrlrange="-3.0718 -0.0698"/>
    <general class="panda" name="act5" joint="joint5" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" ctrlrange="-2.8973 2.8973"/>
    <general class="panda" name="act6" joint="joint6" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" ctrlrange="-0.0175 3.7525"/>
    <general class="panda" name="act7" joint="joint7" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" ctrlrange="-2.8973 2.8973"/>
    <!-- Each finger: position servo; closing on an object squeezes it with up to 70 N. -->
    <general class="panda" name="finger_left" joint="finger_left" gainprm="1500" biasprm="0 -1500 -60" forcerange="-70 70" ctrlrange="0 0.04"/>
    <general class="panda" name="finger_right" joint="finger_right" gainprm="1500" biasprm="0 -1500 -60" forcerange="-70 70" ctrlrange="0 0.04"/>
    <!-- The mover's stage: stiff velocity servos (time constant ~3 ms), so that pushing the object
         does not drag the plate: the mover, not the robot, decides where the plate goes. -->
    <velocity name="plate_vx" joint="plate_x" kv="600" ctrlrange="-0.2 0.2"/>
    <velocity name="plate_vy" joint="plate_y" kv="600" ctrlrange="-0.2 0.2"/>
    <velocity name="plate_wz" joint="plate_yaw" kv="12" ctrlrange="-1.5 1.5"/>
  </actuator>

  <sensor>
    <!-- Robot-object contacts, one per robot collision geom (the object is its only partner). -->
    <contact name="c_lf_pad" geom1="lf_pad" data="found" reduce="mindist"/>
    <contact name="c_rf_pad" geom1="rf_pad" data="found" reduce="mindist"/>
    <contact name="c_hand" geom1="hand_c" data="found" reduce="mindist"/>
    <contact name="c_link7" geom1="link7_c" data="found" reduce="mindist"/>
    <contact name="c_link6" geom1="link6_c" data="found" reduce="mindist"/>
    <contact name="c_link5" geom1="link5_c" data="found" reduce="mindist"/>
  </sensor>
</mujoco>
