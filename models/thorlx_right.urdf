<?xml version="1.0"?>
<!-- THOR-LX lower leg, RIGHT. libthorlx model file: URDF (read with urdfdom) plus the thorlx: extension
     (ignored by other URDF tools) that carries every parameter with its unit and source.
     Axes: SAE J211 (+X anterior, +Y to the dummy's right, +Z inferior). Origin: knee clevis pivot.
     Units in the URDF part: m, kg, kg m^2, rad (URDF convention). Extension values carry their own unit.
     Geometry is estimated from the report's figures and THOR-LX drawings in the public domain (see each source);
     masses are the report's Table 1 components.
     GENERATED FILE, never edit it by hand: this is thorlx_left.urdf mirrored about the X-Z plane
     (y -> -y) by models/mirror_model.py; edit the left file and re-run the script. Revolute axes are kept
     (joint angles are right-hand rotations about the J211 axes in both legs), so the anatomical senses
     of eversion/inversion (X) and internal/external rotation (Z) are those of the left leg swapped. -->
<robot name="thorlx_right" xmlns:thorlx="https://libthorlx.org/urdf-extension/1">
  <thorlx:model side="right" root="knee_clevis"/>

  <!-- knee clevis, knee bumper and the upper half of the upper tibia load cell -->
  <link name="knee_clevis">
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="0.4871"/>
      <inertia ixx="0.000348074" ixy="0" ixz="0" iyy="0.000348074" iyz="0" izz="0.000298349"/>
    </inertial>
  </link>
  <thorlx:link name="knee_clevis" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 35 mm, h = 70 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="Knee_Clevis" mass="0.237" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Molded_Knee_Bumper" mass="0.0111" unit="kg" source="seed Table 1"/>
    <thorlx:component name="upr_Tibia_LoadCell1" mass="0.239" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- lower half of the upper load cell, upper tibia tube, compliant bushing plunger -->
  <link name="upper_tibia">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.5972"/>
      <inertia ixx="0.000975427" ixy="0" ixz="0" iyy="0.000975427" iyz="0" izz="0.00026874"/>
    </inertial>
  </link>
  <thorlx:link name="upper_tibia" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 30 mm, h = 130 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="upr_Tibia_LoadCell2" mass="0.311" unit="kg" source="seed Table 1"/>
    <thorlx:component name="upr_Tibia_Tube" mass="0.0582" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Tibia_Comp_Bush_Plunger" mass="0.228" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- bushing lower flange, neoprene bushing, lower tube, tibia accelerometer, tibia guard, upper half of the lower load cell -->
  <link name="lower_tibia">
    <inertial>
      <origin xyz="0.005 0 0.09" rpy="0 0 0"/>
      <mass value="0.88569"/>
      <inertia ixx="0.00240428" ixy="0" ixz="0" iyy="0.00240428" iyz="0" izz="0.000542485"/>
    </inertial>
  </link>
  <thorlx:link name="lower_tibia" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 35 mm, h = 170 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="Tibia_Comp_Bush_lwr_Flange" mass="0.0423" unit="kg" source="seed Table 1"/>
    <thorlx:component name="PM_tibia_bushing" mass="0.036" unit="kg" source="seed Table 1"/>
    <thorlx:component name="lwr_Tibia_Tube" mass="0.18" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Tibia_TriAxial_Mountng_Plate" mass="0.00739" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Tibia_TriAxial_Accelerometer" mass="0.065" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Tibia_Guard" mass="0.243" unit="kg" source="seed Table 1"/>
    <thorlx:component name="lwr_Tibia_LoadCell1" mass="0.312" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- Achilles canister (spring tube, base, nut), slip-ring pulley and cable -->
  <link name="achilles_assembly">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.34225"/>
      <inertia ixx="0.00057826" ixy="0" ixz="0" iyy="0.00057826" iyz="0" izz="3.85031e-05"/>
    </inertial>
  </link>
  <thorlx:link name="achilles_assembly" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 15 mm, h = 140 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="Achilles_Pulley" mass="0.0658" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Spring_Tube_Base" mass="0.176" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Spring_Tube" mass="0.067" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Retaining_Nut" mass="0.0274" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Cable1" mass="0.00299" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Cable2" mass="0.00306" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- lower half of the lower load cell, top torque base and cap, dorsi-plantar soft stop and base -->
  <link name="lower_cell_torque_base">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.52156"/>
      <inertia ixx="0.000268386" ixy="0" ixz="0" iyy="0.000268386" iyz="0" izz="0.000319456"/>
    </inertial>
  </link>
  <thorlx:link name="lower_cell_torque_base" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 35 mm, h = 50 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="lwr_Tibia_LoadCell2" mass="0.279" unit="kg" source="seed Table 1"/>
    <thorlx:component name="top_Torque_Base" mass="0.191" unit="kg" source="seed Table 1"/>
    <thorlx:component name="top_Torque_Base_Cap" mass="0.0281" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Dorsi_Plantar_SoftStop_Base" mass="0.0176" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Dorsi_Plantar_Soft_Stop" mass="0.00586" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- side ankle bushing plates and potentiometer cover: turn with internal/external rotation, carry the dorsi-plantar pin -->
  <link name="ankle_ie_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03878"/>
      <inertia ixx="2.10058e-05" ixy="0" ixz="0" iyy="1.03413e-05" iyz="0" izz="2.10058e-05"/>
    </inertial>
  </link>
  <thorlx:link name="ankle_ie_rotor" mass_source="sum of the components below" inertia_source="estimate: solid box 40 x 70 x 40 mm (x y z), about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="side_Ankle_Bushing_Plates" mass="0.0296" unit="kg" source="seed Table 1"/>
    <thorlx:component name="side_Ankle_PotentiomtrCover" mass="0.00918" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- torque base centre block with the eversion/inversion soft stop and base -->
  <link name="ankle_center_block">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.07817"/>
      <inertia ixx="2.08453e-05" ixy="0" ixz="0" iyy="2.08453e-05" iyz="0" izz="2.08453e-05"/>
    </inertial>
  </link>
  <thorlx:link name="ankle_center_block" mass_source="sum of the components below" inertia_source="estimate: solid box 40 x 40 x 40 mm (x y z), about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="Torque_Base_CenterBlock" mass="0.0581" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Eversion_Inversion_SoftStop" mass="0.00577" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Evers_Invers_SoftStop_Base" mass="0.0143" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- bottom torque base and cap, front/aft bushing plates, composite sole, heel padding, foot accelerometer, foot skin, Achilles heel and lower mounting posts -->
  <link name="foot">
    <inertial>
      <origin xyz="0.03 0 0.045" rpy="0 0 0"/>
      <mass value="0.80908"/>
      <inertia ixx="0.000788853" ixy="0" ixz="0" iyy="0.00412631" iyz="0" izz="0.00442971"/>
    </inertial>
  </link>
  <thorlx:link name="foot" mass_source="sum of the components below" inertia_source="estimate: solid box 240 x 90 x 60 mm (x y z), about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="btm_Torque_Base_Cap" mass="0.0281" unit="kg" source="seed Table 1"/>
    <thorlx:component name="btm_Torque_Base" mass="0.0753" unit="kg" source="seed Table 1"/>
    <thorlx:component name="fraft_Ankle_Bushing_Plates" mass="0.0296" unit="kg" source="seed Table 1"/>
    <thorlx:component name="frnt_Ankle_PotentiomtrCover" mass="0.00918" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Foot_Composite_Sole" mass="0.177" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Heel_Padding" mass="0.0348" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Foot_TriAxial_Mountng_Plate" mass="0.0052" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Foot_TriAccelerometer" mass="0.0389" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Foot" mass="0.325" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_Heel_Mountng_Post" mass="0.0314" unit="kg" source="seed Table 1"/>
    <thorlx:component name="Achilles_lwr_Mountng_Post" mass="0.0546" unit="kg" source="seed Table 1"/>
  </thorlx:link>

  <!-- tibia skin (fitted in the skin tests only); held by the knee bumper -->
  <link name="tibia_skin">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.00595833" ixy="0" ixz="0" iyy="0.00595833" iyz="0" izz="0.0006875"/>
    </inertial>
  </link>
  <thorlx:link name="tibia_skin" mass_source="sum of the components below" inertia_source="estimate: solid cylinder along the tibia axis, r = 50 mm, h = 350 mm, about its centre of mass; centre of mass estimated from the parts' layout">
    <thorlx:component name="Tibia_skin" mass="0.55" unit="kg" source="seed Table 3 (FE model column)"/>
  </thorlx:link>

  <!-- upper tibia load cell measuring plane (estimate: 70 mm below the knee pivot); a weld whose reaction is the cell wrench -->
  <joint name="upper_load_cell" type="fixed">
    <parent link="knee_clevis"/>
    <child link="upper_tibia"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
  </joint>

  <!-- tibia compliance: translational joint along the tibia axis (report: replaces the neoprene bushing); at 200 mm below the knee pivot (estimate) -->
  <joint name="tibia_slider" type="prismatic">
    <parent link="upper_tibia"/>
    <child link="lower_tibia"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="1e5" velocity="100"/>
  </joint>

  <!-- Achilles canister on the back of the lower tibia (estimate: 50 mm posterior of the tibia axis) -->
  <joint name="achilles_mount" type="fixed">
    <parent link="lower_tibia"/>
    <child link="achilles_assembly"/>
    <origin xyz="-0.05 0 0.06" rpy="0 0 0"/>
  </joint>

  <!-- lower tibia load cell measuring plane, 370 mm below the knee pivot, 50 mm above the ankle (estimate) -->
  <joint name="lower_load_cell" type="fixed">
    <parent link="lower_tibia"/>
    <child link="lower_cell_torque_base"/>
    <origin xyz="0 0 0.17" rpy="0 0 0"/>
  </joint>

  <!-- internal/external rotation about the tibia axis, above the dorsi-plantar pin (report: three revolutes; Appendix II leaves the I/E joints out of the rotated set) -->
  <joint name="ankle_ie" type="revolute">
    <parent link="lower_cell_torque_base"/>
    <child link="ankle_ie_rotor"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="1e5" velocity="100"/>
  </joint>

  <!-- dorsi/plantar flexion pin; the joint frame holds the 15 deg plantarflexion of the zero-moment state (report, Figure 9), so angle 0 = neutral -->
  <joint name="ankle_dorsi" type="revolute">
    <parent link="ankle_ie_rotor"/>
    <child link="ankle_center_block"/>
    <origin xyz="0 0 0" rpy="0 -0.261799 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="1e5" velocity="100"/>
  </joint>

  <!-- eversion/inversion, between the centre block and the foot (Appendix II: evrsA on the front/aft bushing plates, evrsB on the centre block) -->
  <joint name="ankle_eversion" type="revolute">
    <parent link="ankle_center_block"/>
    <child link="foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="1e5" velocity="100"/>
  </joint>

  <!-- the tibia skin hangs from the knee bumper (option tibia_skin) -->
  <joint name="tibia_skin_mount" type="fixed">
    <parent link="knee_clevis"/>
    <child link="tibia_skin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===================== thorlx extension: instruments, sites, options ===================== -->
  <thorlx:load_cell name="upper" joint="upper_load_cell"/>
  <thorlx:load_cell name="lower" joint="lower_load_cell"/>
  <thorlx:parameter name="lower_cell_to_dorsi_axis_z" value="-50" unit="mm" source="estimate: lower cell plane 50 mm above the dorsi-plantar axis; signed along +Z (J211, down), the H of the report's M = -My - Fx H"/>

  <thorlx:site name="ankle_center" link="lower_cell_torque_base" xyz="0 0 50" unit="mm" source="estimate: dorsi-plantar and eversion axes meet at the ankle centre"/>
  <thorlx:site name="tibia_accelerometer" link="lower_tibia" xyz="30 0 50" unit="mm" source="estimate: mid tibia, anterior (report Figure 12); axes = tibia J211 axes"/>
  <thorlx:site name="foot_accelerometer" link="foot" xyz="30 0 40" unit="mm" source="estimate: mid foot (report Figure 12); axes = foot axes (x along the sole)"/>
  <thorlx:site name="heel_post" link="foot" xyz="-55 0 35" unit="mm" source="estimate: Achilles heel mounting post, behind and below the ankle centre"/>
  <thorlx:site name="achilles_pulley" link="achilles_assembly" xyz="5 0 110" unit="mm" source="estimate: slip-ring pulley 50 mm above the ankle centre, 45 mm behind the tibia axis; pulley axis = site y (dummy Y)"/>
  <thorlx:site name="achilles_canister" link="achilles_assembly" xyz="-10 0 -10" unit="mm" source="estimate: cable end inside the canister, 170 mm above the ankle centre"/>
  <thorlx:site name="heel_pad" link="foot" xyz="0 0 45" unit="mm" source="estimate: heel pad centre under the ankle centre (heel impacts aim at the dorsi joint), sole 75 mm below the ankle centre"/>
  <thorlx:site name="ball_of_foot" link="foot" xyz="121 0 55" unit="mm" source="estimate: placed so that in the neutral posture (15 deg plantar) the ball lies 102.5 mm anterior of the dorsi axis (report: ball impacts)"/>
  <thorlx:site name="knee_bumper" link="knee_clevis" xyz="40 0 60" unit="mm" source="estimate: where the tibia skin is held at the knee bumper"/>
  <thorlx:site name="skin_ankle_cuff" link="lower_cell_torque_base" xyz="40 0 30" unit="mm" source="estimate: the skin's lower cuff bears on the ankle's top torque base, below the lower load cell"/>

  <thorlx:option name="achilles_cable" default="on" forces="achilles_cable" description="the Achilles cable (removed in Ball Test 2)"/>
  <thorlx:option name="tibia_skin" default="off" links="tibia_skin" forces="tibia_skin" description="the tibia skin (removed in the lab for all but the skin tests)"/>

  <!-- ===================== thorlx extension: force elements ===================== -->
  <thorlx:force type="tibia_compliance_spring" name="tibia_compliance_spring" joint="tibia_slider">
    <thorlx:param name="K0" value="1000" unit="N/mm" source="seed Table 1, Tibia_Bushing_Spring K0 (short-term)"/>
    <thorlx:param name="Kinf" value="200" unit="N/mm" source="seed Table 1, Tibia_Bushing_Spring K-infinity (long-term)"/>
    <thorlx:param name="beta" value="1000" unit="1/s" source="seed Table 1, Tibia_Bushing_Spring B (decay constant)"/>
  </thorlx:force>

  <!-- Ankle: no public numbers exist for these curves (reference.md); estimated and then checked
       against the public certification corridors (inversion/eversion angle at 6 and 23 N m; Ball 1
       peak ankle moment and lower tibia compression). Angle 0 = zero-moment state. -->
  <thorlx:force type="ankle_soft_stop" name="ankle_dorsi_soft_stop" joint="ankle_dorsi">
    <thorlx:param name="damping" value="0.5" unit="N*m*s/rad" source="estimate: rubber supports and soft stop, about 10 % of critical in the pin-support region"/>
    <thorlx:param name="moment_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="angle_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="bottoming_stiffness" value="0" unit="N*m/deg" source="catalogue effect (soft-stop bottoming), off"/>
    <thorlx:param name="bottoming_angle" value="20" unit="deg" source="catalogue effect: where a stiffer bottoming would start (within the range the ball tests reach)"/>
    <thorlx:curve name="moment" x_unit="deg" y_unit="N*m" source="estimate (report Figure 8 shape: pin supports, soft stop, bottoming); dorsiflexion +, plantarflexion -; tuned to the Ball 1 certification corridors">
      <thorlx:point x="-50" y="-304"/>
      <thorlx:point x="-45" y="-171"/>
      <thorlx:point x="-40" y="-95"/>
      <thorlx:point x="-35" y="-47.5"/>
      <thorlx:point x="-30" y="-22.8"/>
      <thorlx:point x="-20" y="-9.5"/>
      <thorlx:point x="-10" y="-3.8"/>
      <thorlx:point x="0" y="0"/>
      <thorlx:point x="10" y="5.7"/>
      <thorlx:point x="15" y="15.2"/>
      <thorlx:point x="20" y="38"/>
      <thorlx:point x="25" y="85.5"/>
      <thorlx:point x="30" y="171"/>
      <thorlx:point x="35" y="285"/>
      <thorlx:point x="40" y="437"/>
    </thorlx:curve>
  </thorlx:force>

  <thorlx:force type="ankle_soft_stop" name="ankle_eversion_soft_stop" joint="ankle_eversion">
    <thorlx:param name="damping" value="0.1" unit="N*m*s/rad" source="estimate"/>
    <thorlx:param name="moment_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="angle_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="bottoming_stiffness" value="0" unit="N*m/deg" source="catalogue effect (soft-stop bottoming), off"/>
    <thorlx:param name="bottoming_angle" value="45" unit="deg" source="catalogue effect: where a stiffer bottoming would start (the table's last point)"/>
    <thorlx:curve name="moment" x_unit="deg" y_unit="N*m" source="estimate, symmetric; through the middle of the certification corridors (6 N m at 19.4 deg, corridor 17.5-21.3; 23 N m at 32.6 deg, corridor 29.3-35.9)">
      <thorlx:point x="-45" y="-110"/>
      <thorlx:point x="-40" y="-60"/>
      <thorlx:point x="-36" y="-35"/>
      <thorlx:point x="-32.6" y="-23"/>
      <thorlx:point x="-28" y="-16"/>
      <thorlx:point x="-24" y="-10"/>
      <thorlx:point x="-19.4" y="-6"/>
      <thorlx:point x="-15" y="-4.2"/>
      <thorlx:point x="-10" y="-2.6"/>
      <thorlx:point x="-5" y="-1.2"/>
      <thorlx:point x="0" y="0"/>
      <thorlx:point x="5" y="1.2"/>
      <thorlx:point x="10" y="2.6"/>
      <thorlx:point x="15" y="4.2"/>
      <thorlx:point x="19.4" y="6"/>
      <thorlx:point x="24" y="10"/>
      <thorlx:point x="28" y="16"/>
      <thorlx:point x="32.6" y="23"/>
      <thorlx:point x="36" y="35"/>
      <thorlx:point x="40" y="60"/>
      <thorlx:point x="45" y="110"/>
    </thorlx:curve>
  </thorlx:force>

  <thorlx:force type="ankle_soft_stop" name="ankle_ie_soft_stop" joint="ankle_ie">
    <thorlx:param name="damping" value="0.1" unit="N*m*s/rad" source="estimate"/>
    <thorlx:param name="moment_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="angle_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="bottoming_stiffness" value="0" unit="N*m/deg" source="catalogue effect (soft-stop bottoming), off"/>
    <thorlx:param name="bottoming_angle" value="40" unit="deg" source="catalogue effect: where a stiffer bottoming would start (the table's last point)"/>
    <thorlx:curve name="moment" x_unit="deg" y_unit="N*m" source="estimate, symmetric (no public data for internal/external rotation)">
      <thorlx:point x="-40" y="-70"/>
      <thorlx:point x="-35" y="-30"/>
      <thorlx:point x="-30" y="-12"/>
      <thorlx:point x="-20" y="-4"/>
      <thorlx:point x="-10" y="-1.5"/>
      <thorlx:point x="0" y="0"/>
      <thorlx:point x="10" y="1.5"/>
      <thorlx:point x="20" y="4"/>
      <thorlx:point x="30" y="12"/>
      <thorlx:point x="35" y="30"/>
      <thorlx:point x="40" y="70"/>
    </thorlx:curve>
  </thorlx:force>

  <thorlx:force type="achilles_cable" name="achilles_cable" heel_site="heel_post" pulley_site="achilles_pulley" canister_site="achilles_canister">
    <thorlx:param name="pulley_radius" value="10" unit="mm" source="estimate: slip-ring pulley"/>
    <thorlx:param name="wrap_sense" value="1" unit="1" source="geometry: the cable passes behind the pulley"/>
    <thorlx:param name="slack_at_position" value="0" unit="mm" source="estimate: cable just taut in the positioned foot (report Appendix II re-routes it for each posture)"/>
    <thorlx:param name="damping" value="300" unit="N*s/m" source="estimate: foam and neoprene in the canister"/>
    <thorlx:param name="preload" value="0" unit="N" source="estimate: no preload (report gives none)"/>
    <thorlx:param name="take_up_stiffness" value="10000" unit="N/mm" source="estimate: cable and end fittings, only acts with a preload"/>
    <thorlx:param name="force_scale" value="1" unit="1" source="calibration factor, 1 = the tabulated curve"/>
    <thorlx:param name="hysteresis_force" value="0" unit="N" source="off, as in the report's model (its Achilles tests show hysteresis the model lacks)"/>
    <thorlx:param name="hysteresis_stiffness" value="200" unit="N/mm" source="estimate: how fast the hysteresis loop closes, when switched on"/>
    <thorlx:param name="capstan_friction" value="0" unit="1" source="catalogue effect (capstan friction on the pulley), off: the report's slip-ring is frictionless"/>
    <thorlx:param name="capstan_slip_velocity" value="0.01" unit="m/s" source="regularisation of the capstan friction's sign"/>
    <thorlx:curve name="canister" x_unit="mm" y_unit="N" source="estimate: foam (soft), then coil spring, then neoprene bushing stiffening; tuned to the Ball 1 certification corridors">
      <thorlx:point x="0" y="0"/>
      <thorlx:point x="2" y="26"/>
      <thorlx:point x="5" y="97.5"/>
      <thorlx:point x="10" y="325"/>
      <thorlx:point x="15" y="715"/>
      <thorlx:point x="20" y="1300"/>
      <thorlx:point x="25" y="2080"/>
    </thorlx:curve>
  </thorlx:force>

  <thorlx:force type="pad_contact" name="heel_pad" site="heel_pad" target="impactor">
    <thorlx:param name="radius" value="30" unit="mm" source="estimate: heel curvature"/>
    <thorlx:param name="stiffness" value="9.24e5" unit="N/m^1.5" source="Hertz, k = 4/3 E* sqrt(R) with E* = 4 G0 (incompressible), G0 = 1 MPa (seed Table 1 Heel_Padding), R = 30 mm"/>
    <thorlx:param name="damping" value="0.1" unit="s/m" source="estimate: Hunt-Crossley, restitution about 0.67 at 5 m/s, in line with Table 1's G0/Ginf = 2 and beta = 700 1/s"/>
    <thorlx:param name="friction" value="0.5" unit="1" source="estimate: rubber on steel"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="pad_contact" name="ball_of_foot_skin" site="ball_of_foot" target="impactor">
    <thorlx:param name="radius" value="25" unit="mm" source="estimate: ball-of-foot curvature"/>
    <thorlx:param name="stiffness" value="5e6" unit="N/m^1.5" source="estimate: foot skin over the composite sole (seed Table 1 Foot: elastic); softer than bare Hertz on E = 100 MPa to stand for the skin's thickness"/>
    <thorlx:param name="damping" value="0.1" unit="s/m" source="estimate: as the heel pad"/>
    <thorlx:param name="friction" value="0.5" unit="1" source="estimate: rubber on steel"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="tibia_skin" name="tibia_skin" top_site="knee_bumper" bottom_site="skin_ankle_cuff">
    <thorlx:param name="stiffness" value="25" unit="N/mm" source="estimate: rubber skin sleeve, E about 5 MPa, 1400 mm^2 section, 300 mm long"/>
    <thorlx:param name="damping" value="150" unit="N*s/m" source="estimate: sliding of the skin on the tibia guard and knee bumper (report Figure 4 sliding interfaces)"/>
    <thorlx:param name="force_scale" value="1" unit="1" source="estimate: 1 = the sleeve as above; the diagnosis's tibia_skin effect scales it from 0 (no load through the skin)"/>
  </thorlx:force>
  <!-- ===================== catalogue of candidate effects (all at zero strength) =====================
       Each reduces exactly to the base model at zero: a zero-strength element is not even built.
       thorlx-diagnose switches them on and fits their strength. -->
  <thorlx:parameter name="gravity_magnitude" value="0" unit="m/s^2" source="catalogue effect (gravity along +Z, knee up), off: the report ran without gravity"/>
  <thorlx:force type="joint_friction" name="ankle_dorsi_friction" joint="ankle_dorsi">
    <thorlx:param name="coulomb" value="0" unit="N*m" source="catalogue effect (Coulomb friction in the dorsi pin), off"/>
    <thorlx:param name="viscous" value="0" unit="N*m*s/rad" source="catalogue effect (viscous friction in the dorsi pin), off"/>
    <thorlx:param name="slip_velocity" value="0.05" unit="rad/s" source="regularisation of Coulomb friction"/>
  </thorlx:force>
  <thorlx:force type="joint_friction" name="ankle_eversion_friction" joint="ankle_eversion">
    <thorlx:param name="coulomb" value="0" unit="N*m" source="catalogue effect, off"/>
    <thorlx:param name="viscous" value="0" unit="N*m*s/rad" source="catalogue effect, off"/>
    <thorlx:param name="slip_velocity" value="0.05" unit="rad/s" source="regularisation of Coulomb friction"/>
  </thorlx:force>
  <thorlx:force type="joint_friction" name="ankle_ie_friction" joint="ankle_ie">
    <thorlx:param name="coulomb" value="0" unit="N*m" source="catalogue effect, off"/>
    <thorlx:param name="viscous" value="0" unit="N*m*s/rad" source="catalogue effect, off"/>
    <thorlx:param name="slip_velocity" value="0.05" unit="rad/s" source="regularisation of Coulomb friction"/>
  </thorlx:force>
  <thorlx:force type="joint_friction" name="tibia_slider_friction" joint="tibia_slider">
    <thorlx:param name="coulomb" value="0" unit="N" source="catalogue effect (friction of the tibia plunger in its bushing), off"/>
    <thorlx:param name="viscous" value="0" unit="N*s/m" source="catalogue effect, off"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
  </thorlx:force>
  <thorlx:force type="joint_spring" name="ankle_pin_rubber_supports" joint="ankle_dorsi">
    <thorlx:param name="stiffness" value="0" unit="N*m/deg" source="catalogue effect (the rubber supports at both ends of the dorsi pin, which the report left out), off"/>
    <thorlx:param name="damping" value="0" unit="N*m*s/rad" source="catalogue effect, off"/>
  </thorlx:force>
  <thorlx:force type="sensor_calibration" name="lower_cell_fz_calibration" quantity="lower_load_cell.Fz">
    <thorlx:param name="offset" value="0" unit="N" source="catalogue effect (load-cell offset), off"/>
    <thorlx:param name="gain_error" value="0" unit="1" source="catalogue effect (load-cell gain error), off"/>
  </thorlx:force>
  <thorlx:force type="sensor_calibration" name="achilles_cell_calibration" quantity="achilles_cable.tension">
    <thorlx:param name="offset" value="0" unit="N" source="catalogue effect (Achilles load-cell offset), off"/>
    <thorlx:param name="gain_error" value="0" unit="1" source="catalogue effect (Achilles load-cell gain error), off"/>
  </thorlx:force>
</robot>
