<?xml version="1.0" encoding="UTF-8"?>
<!-- The FMI 3.0 interface of the same library that serves modelDescription/modelDescription.xml
     (FMI 2.0): every variable of that file with the same name, value reference, causality,
     variability, unit, display unit, nominal (here through its declaredType), start and
     description, its ModelStructure translated from indices to value references, and what only
     FMI 3.0 can say: the independent variable, the study's linear mode as calculated array
     parameters, and the event indicators as variables.
     build.rs refuses this file when it could disagree with the FMI 2.0 one; the packaged copy has
     its instantiationToken filled in with a hash of this file. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="HalfVehicleRoll"
  instantiationToken="@GUID@"
  description="4-DOF half-vehicle suspension of a Land Rover Defender 110 in the roll plane: body heave and roll over a rigid axle's heave and roll, driven by the road under the left and right tyre. Linear (piecewise linear with tyre lift-off or bump stops), integrated exactly over each communication step (Co-Simulation), or its exact right-hand side and Jacobians for the importer's solver (Model Exchange)."
  author="HalfVehicleRoll developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="written by hand; instantiationToken filled in at build time by the HalfVehicleRoll workspace's model-description crate"
  variableNamingConvention="flat">
  <!-- Model Exchange: the eight vehicle states' derivatives (A x + B u + e in the current mode) and
       the 27 comfort states' (ISO 2631-1 filters and integrals; MTVV taken at completed steps), their
       exact Jacobians both ways (directional and adjoint), and the eight switching functions of
       the tyres and bump stops as event indicators (docs/model.md, "Where the mode changes"). -->
  <ModelExchange
    modelIdentifier="HalfVehicleRoll"
    needsCompletedIntegratorStep="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="true"
    providesAdjointDerivatives="true"/>
  <!-- Co-Simulation: the exact step of each mode; no event mode (the mode switches inside a step
       are located and taken by the FMU itself). Intermediate update is FMI 3.0's way to interpolate
       inputs: an importer that registers the inputs is called back once per step, at its end, for
       the inputs there, and the step follows the straight line to them (first-order hold), exactly. -->
  <CoSimulation
    modelIdentifier="HalfVehicleRoll"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="true"
    providesAdjointDerivatives="true"
    maxOutputDerivativeOrder="1"
    hasEventMode="false"
    providesIntermediateUpdate="true"
    canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/><DisplayUnit name="g" factor="0.10197162129779283"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <!-- Hz: a natural frequency omega_n in rad/s is omega_n / (2 pi) cycles per second. -->
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/><DisplayUnit name="Hz" factor="0.15915494309189535"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/><DisplayUnit name="deg/s2" factor="57.29577951308232"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="m/s3"><BaseUnit m="1" s="-3"/></Unit>
    <Unit name="rad/s3"><BaseUnit rad="1" s="-3"/></Unit>
    <Unit name="m2/s3"><BaseUnit m="2" s="-3"/></Unit>
    <Unit name="m2/s4"><BaseUnit m="2" s="-4"/></Unit>
    <Unit name="m2/s5"><BaseUnit m="2" s="-5"/></Unit>
    <Unit name="rad2/s3"><BaseUnit rad="2" s="-3"/></Unit>
    <Unit name="rad2/s4"><BaseUnit rad="2" s="-4"/></Unit>
    <Unit name="m4/s7"><BaseUnit m="4" s="-7"/></Unit>
    <Unit name="m4/s8"><BaseUnit m="4" s="-8"/></Unit>
    <!-- The vibration dose value's unit: s^(7/4) has no integer exponent, so no BaseUnit. -->
    <Unit name="m/s1.75"/>
  </UnitDefinitions>
  <!-- Why types: the Rust fmi crate (fmi-schema 0.8) refuses unit, displayUnit and nominal on a
       Float64 variable, though FMI 3.0 allows them there, and reads them on a Float64Type. So
       every Float64 takes them from its declaredType, one type per combination the variables use,
       named Quantity[_displayUnit][_nominal_value] (the unit is the quantity's SI unit). build.rs
       resolves them, compares them with the FMI 2.0 file's, and refuses them on a variable. -->
  <TypeDefinitions>
    <Float64Type name="Ratio" unit="1"/>
    <Float64Type name="Force_nominal_5000" unit="N" nominal="5000"/>
    <Float64Type name="Force_nominal_10000" unit="N" nominal="10000"/>
    <Float64Type name="Damping_nominal_500" unit="N.s/m" nominal="500"/>
    <Float64Type name="Damping_nominal_5000" unit="N.s/m" nominal="5000"/>
    <Float64Type name="Stiffness_nominal_50000" unit="N/m" nominal="50000"/>
    <Float64Type name="Stiffness_nominal_100000" unit="N/m" nominal="100000"/>
    <Float64Type name="Stiffness_nominal_200000" unit="N/m" nominal="200000"/>
    <Float64Type name="Mass_nominal_200" unit="kg" nominal="200"/>
    <Float64Type name="Mass_nominal_2000" unit="kg" nominal="2000"/>
    <Float64Type name="Inertia_nominal_50" unit="kg.m2" nominal="50"/>
    <Float64Type name="Inertia_nominal_700" unit="kg.m2" nominal="700"/>
    <Float64Type name="Length_nominal_0.5" unit="m" nominal="0.5"/>
    <Float64Type name="Length_nominal_0.7" unit="m" nominal="0.7"/>
    <Float64Type name="Length_mm_nominal_0.05" unit="m" displayUnit="mm" nominal="0.05"/>
    <Float64Type name="Length_mm_nominal_0.1" unit="m" displayUnit="mm" nominal="0.1"/>
    <Float64Type name="Velocity" unit="m/s"/>
    <Float64Type name="Acceleration" unit="m/s2"/>
    <Float64Type name="Acceleration_nominal_10" unit="m/s2" nominal="10"/>
    <Float64Type name="Acceleration_g_nominal_5" unit="m/s2" displayUnit="g" nominal="5"/>
    <Float64Type name="Acceleration_g_nominal_30" unit="m/s2" displayUnit="g" nominal="30"/>
    <Float64Type name="Angle_deg_nominal_0.05" unit="rad" displayUnit="deg" nominal="0.05"/>
    <Float64Type name="AngularVelocity_Hz" unit="rad/s" displayUnit="Hz"/>
    <Float64Type name="AngularVelocity_deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="AngularVelocity_deg/s_nominal_0.3" unit="rad/s" displayUnit="deg/s" nominal="0.3"/>
    <Float64Type name="AngularAcceleration" unit="rad/s2"/>
    <Float64Type name="AngularAcceleration_deg/s2_nominal_5" unit="rad/s2" displayUnit="deg/s2" nominal="5"/>
    <Float64Type name="AngularAcceleration_deg/s2_nominal_100" unit="rad/s2" displayUnit="deg/s2" nominal="100"/>
    <Float64Type name="VibrationDoseValue" unit="m/s1.75"/>
    <Float64Type name="Jerk" unit="m/s3"/>
    <Float64Type name="AngularJerk" unit="rad/s3"/>
    <Float64Type name="AccelerationSquaredTime" unit="m2/s3"/>
    <Float64Type name="AccelerationSquared" unit="m2/s4"/>
    <Float64Type name="AccelerationSquaredRate" unit="m2/s5"/>
    <Float64Type name="AngularAccelerationSquaredTime" unit="rad2/s3"/>
    <Float64Type name="AngularAccelerationSquared" unit="rad2/s4"/>
    <Float64Type name="AccelerationFourthTime_nominal_10" unit="m4/s7" nominal="10"/>
    <Float64Type name="AccelerationFourth" unit="m4/s8"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that fail: bad arguments, wrong call order, invalid parameters"/>
    <Category name="logStatusWarning" description="Calls that succeed with a warning"/>
    <Category name="logCalls" description="Every FMI call with its arguments (a call illegal in the current state, or refused for a NULL or impossible array before its arguments are read, is reported under logStatusError instead)"/>
    <Category name="logEvents" description="Each switch of a tyre's contact or a bump stop, with its exact time: 't = 1.2345 s: left tyre contact -> air'"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.001"/>
  <!-- The variables of the FMI 2.0 file come first, in its order; see there for units, display
       units and nominals. A derivative attribute names the value reference of its state. -->
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"
      description="Simulation time (in s, the independent variable's implicit unit)"/>
    <Float64 name="z0l" valueReference="1" causality="input" variability="continuous" intermediateUpdate="true"
      description="Road height under the left tyre, z_0l" declaredType="Length_mm_nominal_0.05" start="0"/>
    <Float64 name="z0r" valueReference="2" causality="input" variability="continuous" intermediateUpdate="true"
      description="Road height under the right tyre, z_0r" declaredType="Length_mm_nominal_0.05" start="0"/>
    <Float64 name="dz0l" valueReference="3" causality="input" variability="continuous" intermediateUpdate="true"
      description="Road height rate under the left tyre, dz_0l/dt (drives tyre damping c_t)" declaredType="Velocity" start="0"/>
    <Float64 name="dz0r" valueReference="4" causality="input" variability="continuous" intermediateUpdate="true"
      description="Road height rate under the right tyre, dz_0r/dt (drives tyre damping c_t)" declaredType="Velocity" start="0"/>
    <Float64 name="Fa_l" valueReference="5" causality="input" variability="continuous" intermediateUpdate="true"
      description="Actuator force at the left spring (y = +d), positive pushing body up and axle down" declaredType="Force_nominal_5000" start="0"/>
    <Float64 name="Fa_r" valueReference="6" causality="input" variability="continuous" intermediateUpdate="true"
      description="Actuator force at the right spring (y = -d), positive pushing body up and axle down" declaredType="Force_nominal_5000" start="0"/>
    <Float64 name="zv" valueReference="101" causality="output" variability="continuous"
      description="Body heave at the centre of gravity, z_v" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="zv_dot" valueReference="102" causality="output" variability="continuous"
      description="Body heave velocity, dz_v/dt" derivative="101" declaredType="Velocity"/>
    <Float64 name="zv_ddot" valueReference="103" causality="output" variability="continuous"
      description="Body heave acceleration, d2z_v/dt2" derivative="102" declaredType="Acceleration_g_nominal_5"/>
    <Float64 name="theta_v" valueReference="104" causality="output" variability="continuous"
      description="Body roll angle, theta_v (positive lifts the left side)" declaredType="Angle_deg_nominal_0.05"/>
    <Float64 name="theta_v_dot" valueReference="105" causality="output" variability="continuous"
      description="Body roll rate, dtheta_v/dt" derivative="104" declaredType="AngularVelocity_deg/s_nominal_0.3"/>
    <Float64 name="theta_v_ddot" valueReference="106" causality="output" variability="continuous"
      description="Body roll acceleration, d2theta_v/dt2" derivative="105" declaredType="AngularAcceleration_deg/s2_nominal_5"/>
    <Float64 name="za" valueReference="107" causality="output" variability="continuous"
      description="Axle heave, z_a" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="za_dot" valueReference="108" causality="output" variability="continuous"
      description="Axle heave velocity, dz_a/dt" derivative="107" declaredType="Velocity"/>
    <Float64 name="za_ddot" valueReference="109" causality="output" variability="continuous"
      description="Axle heave acceleration, d2z_a/dt2" derivative="108" declaredType="Acceleration_g_nominal_30"/>
    <Float64 name="theta_a" valueReference="110" causality="output" variability="continuous"
      description="Axle roll angle, theta_a" declaredType="Angle_deg_nominal_0.05"/>
    <Float64 name="theta_a_dot" valueReference="111" causality="output" variability="continuous"
      description="Axle roll rate, dtheta_a/dt" derivative="110" declaredType="AngularVelocity_deg/s"/>
    <Float64 name="theta_a_ddot" valueReference="112" causality="output" variability="continuous"
      description="Axle roll acceleration, d2theta_a/dt2" derivative="111" declaredType="AngularAcceleration_deg/s2_nominal_100"/>
    <Float64 name="f1" valueReference="113" causality="output" variability="continuous"
      description="Ride comfort f1 = |d2z_v/dt2|" declaredType="Acceleration_g_nominal_5"/>
    <Float64 name="f2l" valueReference="114" causality="output" variability="continuous"
      description="Road holding, left f2l = |z_a - z_0l|" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="f2r" valueReference="115" causality="output" variability="continuous"
      description="Road holding, right f2r = |z_a - z_0r|" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="f3" valueReference="116" causality="output" variability="continuous"
      description="Suspension working space f3 = |z_v - z_a|" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="f4" valueReference="117" causality="output" variability="continuous"
      description="Body roll f4 = |theta_v|" declaredType="Angle_deg_nominal_0.05"/>
    <Float64 name="spring_defl_l" valueReference="118" causality="output" variability="continuous"
      description="Left spring deflection z_v + d theta_v - z_a - d theta_a (positive: extension)" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="spring_defl_r" valueReference="119" causality="output" variability="continuous"
      description="Right spring deflection z_v - d theta_v - z_a + d theta_a (positive: extension)" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="Fs_l" valueReference="120" causality="output" variability="continuous"
      description="Left suspension force on the body F_s,l, spring, damper and actuator (positive: pushes body up)" declaredType="Force_nominal_10000"/>
    <Float64 name="Fs_r" valueReference="121" causality="output" variability="continuous"
      description="Right suspension force on the body F_s,r, spring, damper and actuator (positive: pushes body up)" declaredType="Force_nominal_10000"/>
    <Float64 name="Ft_l" valueReference="122" causality="output" variability="continuous"
      description="Left dynamic tyre force F_t,l = k_t (z_0l - z_a - b theta_a) + c_t (dz_0l - dz_a - b dtheta_a) (positive: pushes axle up)" declaredType="Force_nominal_10000"/>
    <Float64 name="Ft_r" valueReference="123" causality="output" variability="continuous"
      description="Right dynamic tyre force F_t,r = k_t (z_0r - z_a + b theta_a) + c_t (dz_0r - dz_a + b dtheta_a) (positive: pushes axle up)" declaredType="Force_nominal_10000"/>
    <Float64 name="Fz_l" valueReference="124" causality="output" variability="continuous"
      description="Total vertical load of the left tyre F_z,l = F_s + F_t,l, F_s = (m_v + m_a) g / 2 the static load (0 off the road with tyre_lift_off; may go negative, outside the model's validity, without)" declaredType="Force_nominal_10000"/>
    <Float64 name="Fz_r" valueReference="125" causality="output" variability="continuous"
      description="Total vertical load of the right tyre F_z,r = F_s + F_t,r" declaredType="Force_nominal_10000"/>
    <Float64 name="LTR" valueReference="126" causality="output" variability="continuous"
      description="Load transfer ratio (F_z,l - F_z,r)/(F_z,l + F_z,r), the roll-plane rollover index: +-1 when one wheel carries everything (0 when neither carries a load)" declaredType="Ratio"/>
    <Float64 name="Fstop_l" valueReference="127" causality="output" variability="continuous"
      description="Left bump-stop force on the body F_stop,l (positive: pushes body up; 0 off the stops, and always with k_stop = 0)" declaredType="Force_nominal_10000"/>
    <Float64 name="Fstop_r" valueReference="128" causality="output" variability="continuous"
      description="Right bump-stop force on the body F_stop,r (positive: pushes body up)" declaredType="Force_nominal_10000"/>
    <Boolean name="contact_l" valueReference="129" causality="output" variability="discrete"
      description="Whether the left wheel is on the road: with tyre_lift_off its contact state; without, whether its load F_z,l is &gt;= 0 (false: the linear tyre pulls, outside the model's validity)"/>
    <Boolean name="contact_r" valueReference="130" causality="output" variability="discrete"
      description="Whether the right wheel is on the road (as contact_l)"/>
    <Float64 name="aw_z" valueReference="131" causality="output" variability="continuous"
      description="ISO 2631-1 Wk-weighted vertical acceleration of the body at its centre, a_w,z = Wk(d2z_v/dt2)" declaredType="Acceleration"/>
    <Float64 name="aw_seat" valueReference="132" causality="output" variability="continuous"
      description="ISO 2631-1 Wk-weighted vertical acceleration at the seat, Wk(d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Acceleration"/>
    <Float64 name="aw_roll" valueReference="133" causality="output" variability="continuous"
      description="ISO 2631-1 We-weighted roll acceleration of the body, We(d2theta_v/dt2)" declaredType="AngularAcceleration"/>
    <Float64 name="aw_z_rms" valueReference="134" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_z since the start time, sqrt(integral of aw_z^2 dt / (t - t_start)) (ISO 2631-1 Eq. 1; 0 at the start)" declaredType="Acceleration"/>
    <Float64 name="aw_seat_rms" valueReference="135" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_seat since the start time (0 at the start)" declaredType="Acceleration"/>
    <Float64 name="aw_roll_rms" valueReference="136" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_roll since the start time (0 at the start)" declaredType="AngularAcceleration"/>
    <Float64 name="aw_z_running_rms" valueReference="137" causality="output" variability="continuous"
      description="Running r.m.s. of aw_z by ISO 2631-1 Eq. 3, exponential averaging with tau = 1 s" declaredType="Acceleration"/>
    <Float64 name="aw_z_mtvv" valueReference="138" causality="output" variability="continuous"
      description="Maximum transient vibration value of aw_z: the largest aw_z_running_rms since the start time (ISO 2631-1 Eq. 4; located inside steps in Co-Simulation, in Model Exchange the largest at the points the solver accepts and at events)" declaredType="Acceleration"/>
    <Float64 name="vdv_z" valueReference="139" causality="output" variability="continuous"
      description="Vibration dose value of aw_z since the start time, (integral of aw_z^4 dt)^(1/4) (ISO 2631-1 Eq. 5)" declaredType="VibrationDoseValue"/>
    <Float64 name="m_v" valueReference="201" causality="parameter" variability="tunable" initial="exact"
      description="Sprung (body) mass m_v" declaredType="Mass_nominal_2000" start="2125"/>
    <Float64 name="I_vx" valueReference="202" causality="parameter" variability="tunable" initial="exact"
      description="Sprung-mass roll inertia I_vx" declaredType="Inertia_nominal_700" start="744"/>
    <Float64 name="m_a" valueReference="203" causality="parameter" variability="tunable" initial="exact"
      description="Unsprung mass (axle with two wheels) m_a" declaredType="Mass_nominal_200" start="232"/>
    <Float64 name="I_ax" valueReference="204" causality="parameter" variability="tunable" initial="exact"
      description="Unsprung-mass roll inertia I_ax" declaredType="Inertia_nominal_50" start="45.08"/>
    <Float64 name="k" valueReference="205" causality="parameter" variability="tunable" initial="exact"
      description="Suspension spring stiffness k, each side" declaredType="Stiffness_nominal_50000" start="55000"/>
    <Float64 name="c" valueReference="206" causality="parameter" variability="tunable" initial="exact"
      description="Suspension damping c, each side" declaredType="Damping_nominal_5000" start="5700"/>
    <Float64 name="k_t" valueReference="207" causality="parameter" variability="tunable" initial="exact"
      description="Tyre stiffness k_t, each side" declaredType="Stiffness_nominal_200000" start="200000"/>
    <Float64 name="c_t" valueReference="208" causality="parameter" variability="tunable" initial="exact"
      description="Tyre damping c_t, each side" declaredType="Damping_nominal_500" start="0"/>
    <Float64 name="d" valueReference="209" causality="parameter" variability="tunable" initial="exact"
      description="Half the lateral distance between the spring/damper units d (not published by the study: chosen to match its roll amplitude)" declaredType="Length_nominal_0.5" start="0.47"/>
    <Float64 name="b" valueReference="210" causality="parameter" variability="tunable" initial="exact"
      description="Half track, half the lateral distance between the tyre contact points b (half of the Defender 110's 1.486 m track)" declaredType="Length_nominal_0.7" start="0.743"/>
    <Float64 name="g" valueReference="211" causality="parameter" variability="tunable" initial="exact"
      description="Gravitational acceleration g, for the static tyre loads F_s = (m_v + m_a) g / 2" declaredType="Acceleration_nominal_10" start="9.81"/>
    <Float64 name="k_stop" valueReference="212" causality="parameter" variability="tunable" initial="exact"
      description="Bump-stop stiffness k_stop, each side, in parallel with the spring beyond a clearance (0: no bump stops)" declaredType="Stiffness_nominal_100000" start="0"/>
    <Float64 name="clearance_jounce" valueReference="213" causality="parameter" variability="tunable" initial="exact"
      description="Jounce clearance s_j: the suspension compression from the static position at which the jounce stop is met" declaredType="Length_mm_nominal_0.1" start="0.1"/>
    <Float64 name="clearance_rebound" valueReference="214" causality="parameter" variability="tunable" initial="exact"
      description="Rebound clearance s_r: the suspension extension from the static position at which the rebound stop is met" declaredType="Length_mm_nominal_0.1" start="0.1"/>
    <Boolean name="tyre_lift_off" valueReference="215" causality="parameter" variability="fixed" initial="exact"
      description="Whether a tyre lifts off the road instead of pulling the wheel down (false: the study's linear tyre)" start="false"/>
    <Float64 name="y_seat" valueReference="216" causality="parameter" variability="tunable" initial="exact"
      description="Lateral offset y_seat of the seat whose weighted acceleration is aw_seat, from the body's centre (positive toward the left wheel, as y; |y_seat| at most 10 m)" declaredType="Length_nominal_0.5" start="0.4"/>
    <Float64 name="zv_start" valueReference="301" causality="parameter" variability="fixed" initial="exact"
      description="Initial body heave z_v(0), deviation from static equilibrium" declaredType="Length_mm_nominal_0.05" start="0"/>
    <Float64 name="theta_v_start" valueReference="302" causality="parameter" variability="fixed" initial="exact"
      description="Initial body roll theta_v(0)" declaredType="Angle_deg_nominal_0.05" start="0"/>
    <Float64 name="za_start" valueReference="303" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle heave z_a(0)" declaredType="Length_mm_nominal_0.05" start="0"/>
    <Float64 name="theta_a_start" valueReference="304" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle roll theta_a(0)" declaredType="Angle_deg_nominal_0.05" start="0"/>
    <Float64 name="zv_dot_start" valueReference="305" causality="parameter" variability="fixed" initial="exact"
      description="Initial body heave velocity dz_v/dt(0)" declaredType="Velocity" start="0"/>
    <Float64 name="theta_v_dot_start" valueReference="306" causality="parameter" variability="fixed" initial="exact"
      description="Initial body roll rate dtheta_v/dt(0)" declaredType="AngularVelocity_deg/s_nominal_0.3" start="0"/>
    <Float64 name="za_dot_start" valueReference="307" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle heave velocity dz_a/dt(0)" declaredType="Velocity" start="0"/>
    <Float64 name="theta_a_dot_start" valueReference="308" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle roll rate dtheta_a/dt(0)" declaredType="AngularVelocity_deg/s" start="0"/>
    <Boolean name="comfort" valueReference="217" causality="parameter" variability="fixed" initial="exact"
      description="Whether the ISO 2631-1 comfort outputs (aw_z ... vdv_z) are computed (false: they stay 0, Model Exchange's comfort states do not move, and a Co-Simulation step costs the vehicle's alone: a third of the time at 1 ms, far less for a long step)" start="true"/>

    <!-- Model Exchange's comfort states after the vehicle's eight, as in the FMI 2.0 file. -->
    <Float64 name="w_z[1]" valueReference="601" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 1 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[2]" valueReference="602" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 2 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[3]" valueReference="603" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 3 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[4]" valueReference="604" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 4 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[5]" valueReference="605" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 5 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[6]" valueReference="606" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 6 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[7]" valueReference="607" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 7 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_z[8]" valueReference="608" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 8 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[1]" valueReference="609" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 1 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[2]" valueReference="610" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 2 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[3]" valueReference="611" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 3 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[4]" valueReference="612" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 4 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[5]" valueReference="613" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 5 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[6]" valueReference="614" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 6 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[7]" valueReference="615" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 7 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_seat[8]" valueReference="616" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 8 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="Acceleration" start="0"/>
    <Float64 name="w_roll[1]" valueReference="617" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 1 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="w_roll[2]" valueReference="618" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 2 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="w_roll[3]" valueReference="619" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 3 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="w_roll[4]" valueReference="620" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 4 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="w_roll[5]" valueReference="621" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 5 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="w_roll[6]" valueReference="622" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 6 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU" declaredType="AngularAcceleration" start="0"/>
    <Float64 name="int_aw_z2" valueReference="623" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_z^2 dt since the start time (aw_z_rms = sqrt(int_aw_z2 / (t - t_start)))" declaredType="AccelerationSquaredTime" start="0"/>
    <Float64 name="int_aw_seat2" valueReference="624" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_seat^2 dt since the start time" declaredType="AccelerationSquaredTime" start="0"/>
    <Float64 name="int_aw_roll2" valueReference="625" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_roll^2 dt since the start time" declaredType="AngularAccelerationSquaredTime" start="0"/>
    <Float64 name="int_aw_z4" valueReference="626" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_z^4 dt since the start time (vdv_z = int_aw_z4^(1/4))" declaredType="AccelerationFourthTime_nominal_10" start="0"/>
    <Float64 name="aw_z_ms_running" valueReference="627" causality="local" variability="continuous" initial="exact"
      description="Running mean square m of aw_z by ISO 2631-1 Eq. 3, dm/dt = (aw_z^2 - m)/tau with tau = 1 s (aw_z_running_rms = sqrt(m))" declaredType="AccelerationSquared" start="0"/>
    <Float64 name="der(w_z[1])" valueReference="651" causality="local" variability="continuous"
      description="Time derivative of w_z[1]: row 1 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="601"/>
    <Float64 name="der(w_z[2])" valueReference="652" causality="local" variability="continuous"
      description="Time derivative of w_z[2]: row 2 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="602"/>
    <Float64 name="der(w_z[3])" valueReference="653" causality="local" variability="continuous"
      description="Time derivative of w_z[3]: row 3 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="603"/>
    <Float64 name="der(w_z[4])" valueReference="654" causality="local" variability="continuous"
      description="Time derivative of w_z[4]: row 4 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="604"/>
    <Float64 name="der(w_z[5])" valueReference="655" causality="local" variability="continuous"
      description="Time derivative of w_z[5]: row 5 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="605"/>
    <Float64 name="der(w_z[6])" valueReference="656" causality="local" variability="continuous"
      description="Time derivative of w_z[6]: row 6 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="606"/>
    <Float64 name="der(w_z[7])" valueReference="657" causality="local" variability="continuous"
      description="Time derivative of w_z[7]: row 7 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="607"/>
    <Float64 name="der(w_z[8])" valueReference="658" causality="local" variability="continuous"
      description="Time derivative of w_z[8]: row 8 of the Wk realization, a w + b (d2z_v/dt2)" declaredType="Jerk" derivative="608"/>
    <Float64 name="der(w_seat[1])" valueReference="659" causality="local" variability="continuous"
      description="Time derivative of w_seat[1]: row 1 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="609"/>
    <Float64 name="der(w_seat[2])" valueReference="660" causality="local" variability="continuous"
      description="Time derivative of w_seat[2]: row 2 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="610"/>
    <Float64 name="der(w_seat[3])" valueReference="661" causality="local" variability="continuous"
      description="Time derivative of w_seat[3]: row 3 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="611"/>
    <Float64 name="der(w_seat[4])" valueReference="662" causality="local" variability="continuous"
      description="Time derivative of w_seat[4]: row 4 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="612"/>
    <Float64 name="der(w_seat[5])" valueReference="663" causality="local" variability="continuous"
      description="Time derivative of w_seat[5]: row 5 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="613"/>
    <Float64 name="der(w_seat[6])" valueReference="664" causality="local" variability="continuous"
      description="Time derivative of w_seat[6]: row 6 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="614"/>
    <Float64 name="der(w_seat[7])" valueReference="665" causality="local" variability="continuous"
      description="Time derivative of w_seat[7]: row 7 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="615"/>
    <Float64 name="der(w_seat[8])" valueReference="666" causality="local" variability="continuous"
      description="Time derivative of w_seat[8]: row 8 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)" declaredType="Jerk" derivative="616"/>
    <Float64 name="der(w_roll[1])" valueReference="667" causality="local" variability="continuous"
      description="Time derivative of w_roll[1]: row 1 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="617"/>
    <Float64 name="der(w_roll[2])" valueReference="668" causality="local" variability="continuous"
      description="Time derivative of w_roll[2]: row 2 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="618"/>
    <Float64 name="der(w_roll[3])" valueReference="669" causality="local" variability="continuous"
      description="Time derivative of w_roll[3]: row 3 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="619"/>
    <Float64 name="der(w_roll[4])" valueReference="670" causality="local" variability="continuous"
      description="Time derivative of w_roll[4]: row 4 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="620"/>
    <Float64 name="der(w_roll[5])" valueReference="671" causality="local" variability="continuous"
      description="Time derivative of w_roll[5]: row 5 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="621"/>
    <Float64 name="der(w_roll[6])" valueReference="672" causality="local" variability="continuous"
      description="Time derivative of w_roll[6]: row 6 of the We realization, a w + b (d2theta_v/dt2)" declaredType="AngularJerk" derivative="622"/>
    <Float64 name="der(int_aw_z2)" valueReference="673" causality="local" variability="continuous"
      description="Time derivative of int_aw_z2, aw_z^2" declaredType="AccelerationSquared" derivative="623"/>
    <Float64 name="der(int_aw_seat2)" valueReference="674" causality="local" variability="continuous"
      description="Time derivative of int_aw_seat2, aw_seat^2" declaredType="AccelerationSquared" derivative="624"/>
    <Float64 name="der(int_aw_roll2)" valueReference="675" causality="local" variability="continuous"
      description="Time derivative of int_aw_roll2, aw_roll^2" declaredType="AngularAccelerationSquared" derivative="625"/>
    <Float64 name="der(int_aw_z4)" valueReference="676" causality="local" variability="continuous"
      description="Time derivative of int_aw_z4, aw_z^4" declaredType="AccelerationFourth" derivative="626"/>
    <Float64 name="der(aw_z_ms_running)" valueReference="677" causality="local" variability="continuous"
      description="Time derivative of aw_z_ms_running, (aw_z^2 - m)/tau" declaredType="AccelerationSquaredRate" derivative="627"/>

    <!-- The event indicators of Model Exchange, in docs/model.md's order (ModelStructure lists
         them as EventIndicators): each switching function signed to be >= 0 while the current
         mode holds, or 1 while the mode does not watch it. -->
    <Float64 name="event_F_lin_l" valueReference="401" causality="local" variability="continuous"
      description="Event indicator of the left tyre's linear load F_lin,l = k_t delta_t,l + c_t d(delta_t,l)/dt (lift-off)" declaredType="Force_nominal_10000"/>
    <Float64 name="event_F_lin_r" valueReference="402" causality="local" variability="continuous"
      description="Event indicator of the right tyre's linear load F_lin,r (lift-off)" declaredType="Force_nominal_10000"/>
    <Float64 name="event_delta_t_l" valueReference="403" causality="local" variability="continuous"
      description="Event indicator of the left tyre's compression delta_t,l = F_s/k_t + z_0l - z_a - b theta_a (touch-down)" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="event_delta_t_r" valueReference="404" causality="local" variability="continuous"
      description="Event indicator of the right tyre's compression delta_t,r = F_s/k_t + z_0r - z_a + b theta_a (touch-down)" declaredType="Length_mm_nominal_0.05"/>
    <Float64 name="event_sigma_j_l" valueReference="405" causality="local" variability="continuous"
      description="Event indicator of the left jounce stop, sigma_j,l = delta_l + s_j (delta_l the left spring deflection)" declaredType="Length_mm_nominal_0.1"/>
    <Float64 name="event_sigma_j_r" valueReference="406" causality="local" variability="continuous"
      description="Event indicator of the right jounce stop, sigma_j,r = delta_r + s_j" declaredType="Length_mm_nominal_0.1"/>
    <Float64 name="event_sigma_r_l" valueReference="407" causality="local" variability="continuous"
      description="Event indicator of the left rebound stop, sigma_r,l = s_r - delta_l" declaredType="Length_mm_nominal_0.1"/>
    <Float64 name="event_sigma_r_r" valueReference="408" causality="local" variability="continuous"
      description="Event indicator of the right rebound stop, sigma_r,r = s_r - delta_r" declaredType="Length_mm_nominal_0.1"/>
    <!-- The study's linear mode (both tyres on the road, no bump stop) at the current parameters,
         x' = A x + B u, y = C x + D u + y0, with
         x = (zv, theta_v, za, theta_a, zv_dot, theta_v_dot, za_dot, theta_a_dot),
         u = (z0l, z0r, dz0l, dz0r, Fa_l, Fa_r),
         y = (zv, theta_v, za, theta_a, zv_dot, theta_v_dot, za_dot, theta_a_dot, zv_ddot,
              theta_v_ddot, za_ddot, theta_a_ddot, za-z0l, za-z0r, zv-za, spring_defl_l,
              spring_defl_r, Fs_l, Fs_r, Ft_l, Ft_r, Fz_l, Fz_r, Fstop_l, Fstop_r),
         each entry in the SI units of its row and column; arrays are row-major. Its four modes are
         sorted by omega_n ascending. -->
    <Float64 name="A" valueReference="501" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="State matrix A of the study's linear mode (both tyres on the road, no bump stop), x' = A x + B u, row-major">
      <Dimension start="8"/>
      <Dimension start="8"/>
    </Float64>
    <Float64 name="B" valueReference="502" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Input matrix B of the study's linear mode, u = (z0l, z0r, dz0l, dz0r, Fa_l, Fa_r), row-major">
      <Dimension start="8"/>
      <Dimension start="6"/>
    </Float64>
    <Float64 name="C" valueReference="503" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Output matrix C of the study's linear mode, y = C x + D u + y0 over the model's 25 signals, row-major">
      <Dimension start="25"/>
      <Dimension start="8"/>
    </Float64>
    <Float64 name="D" valueReference="504" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Feedthrough matrix D of the study's linear mode, y = C x + D u + y0, row-major">
      <Dimension start="25"/>
      <Dimension start="6"/>
    </Float64>
    <Float64 name="y0" valueReference="505" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Constant term y0 of the study's linear mode's 25 signals, y = C x + D u + y0 (the static tyre loads F_s in the rows of Fz_l and Fz_r)">
      <Dimension start="25"/>
    </Float64>
    <Float64 name="omega_n" valueReference="506" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Undamped natural frequencies of the study's linear mode's four modes, ascending: |lambda| of a complex pair lambda, sqrt(l1 l2) of two real eigenvalues l1, l2 paired as one mode"
      declaredType="AngularVelocity_Hz">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="zeta" valueReference="507" causality="calculatedParameter" variability="tunable" initial="calculated"
      description="Damping ratios of the same four modes: -Re(lambda)/|lambda| of a complex pair, -(l1 + l2)/(2 sqrt(l1 l2)) of a real pair"
      declaredType="Ratio">
      <Dimension start="4"/>
    </Float64>
  </ModelVariables>
  <!-- The FMI 2.0 file's ModelStructure with value references for indices. InitialUnknown adds
       the calculated parameters, as FMI 3.0 lists them there, with the parameters they depend on:
       the masses, inertias and geometry and the springs and dampers (the road and the actuators
       enter B and D through the tyres and the geometry alone), and y0 the static loads
       (m_v + m_a) g / 2. -->
  <ModelStructure>
    <Output valueReference="101" dependencies="101"/> <!-- zv -->
    <Output valueReference="102" dependencies="102"/> <!-- zv_dot -->
    <Output valueReference="103" dependencies="5 6 101 102 104 107 108 110"/> <!-- zv_ddot -->
    <Output valueReference="104" dependencies="104"/> <!-- theta_v -->
    <Output valueReference="105" dependencies="105"/> <!-- theta_v_dot -->
    <Output valueReference="106" dependencies="5 6 101 104 105 107 110 111"/> <!-- theta_v_ddot -->
    <Output valueReference="107" dependencies="107"/> <!-- za -->
    <Output valueReference="108" dependencies="108"/> <!-- za_dot -->
    <Output valueReference="109" dependencies="1 2 3 4 5 6 101 102 104 107 108 110 111"/> <!-- za_ddot -->
    <Output valueReference="110" dependencies="110"/> <!-- theta_a -->
    <Output valueReference="111" dependencies="111"/> <!-- theta_a_dot -->
    <Output valueReference="112" dependencies="1 2 3 4 5 6 101 104 105 107 108 110 111"/> <!-- theta_a_ddot -->
    <Output valueReference="113" dependencies="5 6 101 102 104 107 108 110"/> <!-- f1 -->
    <Output valueReference="114" dependencies="1 107"/> <!-- f2l -->
    <Output valueReference="115" dependencies="2 107"/> <!-- f2r -->
    <Output valueReference="116" dependencies="101 107"/> <!-- f3 -->
    <Output valueReference="117" dependencies="104"/> <!-- f4 -->
    <Output valueReference="118" dependencies="101 104 107 110"/> <!-- spring_defl_l -->
    <Output valueReference="119" dependencies="101 104 107 110"/> <!-- spring_defl_r -->
    <Output valueReference="120" dependencies="5 101 102 104 105 107 108 110 111"/> <!-- Fs_l -->
    <Output valueReference="121" dependencies="6 101 102 104 105 107 108 110 111"/> <!-- Fs_r -->
    <Output valueReference="122" dependencies="1 3 107 108 110 111"/> <!-- Ft_l -->
    <Output valueReference="123" dependencies="2 4 107 108 110 111"/> <!-- Ft_r -->
    <Output valueReference="124" dependencies="1 3 107 108 110 111"/> <!-- Fz_l -->
    <Output valueReference="125" dependencies="2 4 107 108 110 111"/> <!-- Fz_r -->
    <Output valueReference="126" dependencies="1 2 3 4 107 108 110 111"/> <!-- LTR -->
    <Output valueReference="127" dependencies="101 104 107 110"/> <!-- Fstop_l -->
    <Output valueReference="128" dependencies="101 104 107 110"/> <!-- Fstop_r -->
    <Output valueReference="129" dependencies="1 3 107 108 110 111"/> <!-- contact_l -->
    <Output valueReference="130" dependencies="2 4 107 108 110 111"/> <!-- contact_r -->
    <Output valueReference="131" dependencies="605 606 607 608"/> <!-- aw_z -->
    <Output valueReference="132" dependencies="613 614 615 616"/> <!-- aw_seat -->
    <Output valueReference="133" dependencies="621 622"/> <!-- aw_roll -->
    <Output valueReference="134" dependencies="623"/> <!-- aw_z_rms -->
    <Output valueReference="135" dependencies="624"/> <!-- aw_seat_rms -->
    <Output valueReference="136" dependencies="625"/> <!-- aw_roll_rms -->
    <Output valueReference="137" dependencies="627"/> <!-- aw_z_running_rms -->
    <Output valueReference="138" dependencies=""/> <!-- aw_z_mtvv -->
    <Output valueReference="139" dependencies="626"/> <!-- vdv_z -->
    <ContinuousStateDerivative valueReference="102" dependencies="102"/> <!-- zv_dot -->
    <ContinuousStateDerivative valueReference="105" dependencies="105"/> <!-- theta_v_dot -->
    <ContinuousStateDerivative valueReference="108" dependencies="108"/> <!-- za_dot -->
    <ContinuousStateDerivative valueReference="111" dependencies="111"/> <!-- theta_a_dot -->
    <ContinuousStateDerivative valueReference="103" dependencies="5 6 101 102 104 107 108 110"/> <!-- zv_ddot -->
    <ContinuousStateDerivative valueReference="106" dependencies="5 6 101 104 105 107 110 111"/> <!-- theta_v_ddot -->
    <ContinuousStateDerivative valueReference="109" dependencies="1 2 3 4 5 6 101 102 104 107 108 110 111"/> <!-- za_ddot -->
    <ContinuousStateDerivative valueReference="112" dependencies="1 2 3 4 5 6 101 104 105 107 108 110 111"/> <!-- theta_a_ddot -->
    <ContinuousStateDerivative valueReference="651" dependencies="602"/> <!-- der(w_z[1]) -->
    <ContinuousStateDerivative valueReference="652" dependencies="5 6 101 102 104 107 108 110 601 602"/> <!-- der(w_z[2]) -->
    <ContinuousStateDerivative valueReference="653" dependencies="604"/> <!-- der(w_z[3]) -->
    <ContinuousStateDerivative valueReference="654" dependencies="5 6 101 102 104 107 108 110 601 602 603 604"/> <!-- der(w_z[4]) -->
    <ContinuousStateDerivative valueReference="655" dependencies="606"/> <!-- der(w_z[5]) -->
    <ContinuousStateDerivative valueReference="656" dependencies="603 605 606"/> <!-- der(w_z[6]) -->
    <ContinuousStateDerivative valueReference="657" dependencies="608"/> <!-- der(w_z[7]) -->
    <ContinuousStateDerivative valueReference="658" dependencies="605 606 607 608"/> <!-- der(w_z[8]) -->
    <ContinuousStateDerivative valueReference="659" dependencies="610"/> <!-- der(w_seat[1]) -->
    <ContinuousStateDerivative valueReference="660" dependencies="5 6 101 102 104 105 107 108 110 111 609 610"/> <!-- der(w_seat[2]) -->
    <ContinuousStateDerivative valueReference="661" dependencies="612"/> <!-- der(w_seat[3]) -->
    <ContinuousStateDerivative valueReference="662" dependencies="5 6 101 102 104 105 107 108 110 111 609 610 611 612"/> <!-- der(w_seat[4]) -->
    <ContinuousStateDerivative valueReference="663" dependencies="614"/> <!-- der(w_seat[5]) -->
    <ContinuousStateDerivative valueReference="664" dependencies="611 613 614"/> <!-- der(w_seat[6]) -->
    <ContinuousStateDerivative valueReference="665" dependencies="616"/> <!-- der(w_seat[7]) -->
    <ContinuousStateDerivative valueReference="666" dependencies="613 614 615 616"/> <!-- der(w_seat[8]) -->
    <ContinuousStateDerivative valueReference="667" dependencies="618"/> <!-- der(w_roll[1]) -->
    <ContinuousStateDerivative valueReference="668" dependencies="5 6 101 104 105 107 110 111 617 618"/> <!-- der(w_roll[2]) -->
    <ContinuousStateDerivative valueReference="669" dependencies="620"/> <!-- der(w_roll[3]) -->
    <ContinuousStateDerivative valueReference="670" dependencies="5 6 101 104 105 107 110 111 617 618 619 620"/> <!-- der(w_roll[4]) -->
    <ContinuousStateDerivative valueReference="671" dependencies="622"/> <!-- der(w_roll[5]) -->
    <ContinuousStateDerivative valueReference="672" dependencies="619 621 622"/> <!-- der(w_roll[6]) -->
    <ContinuousStateDerivative valueReference="673" dependencies="605 606 607 608"/> <!-- der(int_aw_z2) -->
    <ContinuousStateDerivative valueReference="674" dependencies="613 614 615 616"/> <!-- der(int_aw_seat2) -->
    <ContinuousStateDerivative valueReference="675" dependencies="621 622"/> <!-- der(int_aw_roll2) -->
    <ContinuousStateDerivative valueReference="676" dependencies="605 606 607 608"/> <!-- der(int_aw_z4) -->
    <ContinuousStateDerivative valueReference="677" dependencies="605 606 607 608 627"/> <!-- der(aw_z_ms_running) -->
    <InitialUnknown valueReference="101"/> <!-- zv -->
    <InitialUnknown valueReference="102"/> <!-- zv_dot -->
    <InitialUnknown valueReference="103"/> <!-- zv_ddot -->
    <InitialUnknown valueReference="104"/> <!-- theta_v -->
    <InitialUnknown valueReference="105"/> <!-- theta_v_dot -->
    <InitialUnknown valueReference="106"/> <!-- theta_v_ddot -->
    <InitialUnknown valueReference="107"/> <!-- za -->
    <InitialUnknown valueReference="108"/> <!-- za_dot -->
    <InitialUnknown valueReference="109"/> <!-- za_ddot -->
    <InitialUnknown valueReference="110"/> <!-- theta_a -->
    <InitialUnknown valueReference="111"/> <!-- theta_a_dot -->
    <InitialUnknown valueReference="112"/> <!-- theta_a_ddot -->
    <InitialUnknown valueReference="113"/> <!-- f1 -->
    <InitialUnknown valueReference="114"/> <!-- f2l -->
    <InitialUnknown valueReference="115"/> <!-- f2r -->
    <InitialUnknown valueReference="116"/> <!-- f3 -->
    <InitialUnknown valueReference="117"/> <!-- f4 -->
    <InitialUnknown valueReference="118"/> <!-- spring_defl_l -->
    <InitialUnknown valueReference="119"/> <!-- spring_defl_r -->
    <InitialUnknown valueReference="120"/> <!-- Fs_l -->
    <InitialUnknown valueReference="121"/> <!-- Fs_r -->
    <InitialUnknown valueReference="122"/> <!-- Ft_l -->
    <InitialUnknown valueReference="123"/> <!-- Ft_r -->
    <InitialUnknown valueReference="124"/> <!-- Fz_l -->
    <InitialUnknown valueReference="125"/> <!-- Fz_r -->
    <InitialUnknown valueReference="126"/> <!-- LTR -->
    <InitialUnknown valueReference="127"/> <!-- Fstop_l -->
    <InitialUnknown valueReference="128"/> <!-- Fstop_r -->
    <InitialUnknown valueReference="129"/> <!-- contact_l -->
    <InitialUnknown valueReference="130"/> <!-- contact_r -->
    <InitialUnknown valueReference="131"/> <!-- aw_z -->
    <InitialUnknown valueReference="132"/> <!-- aw_seat -->
    <InitialUnknown valueReference="133"/> <!-- aw_roll -->
    <InitialUnknown valueReference="134"/> <!-- aw_z_rms -->
    <InitialUnknown valueReference="135"/> <!-- aw_seat_rms -->
    <InitialUnknown valueReference="136"/> <!-- aw_roll_rms -->
    <InitialUnknown valueReference="137"/> <!-- aw_z_running_rms -->
    <InitialUnknown valueReference="138"/> <!-- aw_z_mtvv -->
    <InitialUnknown valueReference="139"/> <!-- vdv_z -->
    <InitialUnknown valueReference="651"/> <!-- der(w_z[1]) -->
    <InitialUnknown valueReference="652"/> <!-- der(w_z[2]) -->
    <InitialUnknown valueReference="653"/> <!-- der(w_z[3]) -->
    <InitialUnknown valueReference="654"/> <!-- der(w_z[4]) -->
    <InitialUnknown valueReference="655"/> <!-- der(w_z[5]) -->
    <InitialUnknown valueReference="656"/> <!-- der(w_z[6]) -->
    <InitialUnknown valueReference="657"/> <!-- der(w_z[7]) -->
    <InitialUnknown valueReference="658"/> <!-- der(w_z[8]) -->
    <InitialUnknown valueReference="659"/> <!-- der(w_seat[1]) -->
    <InitialUnknown valueReference="660"/> <!-- der(w_seat[2]) -->
    <InitialUnknown valueReference="661"/> <!-- der(w_seat[3]) -->
    <InitialUnknown valueReference="662"/> <!-- der(w_seat[4]) -->
    <InitialUnknown valueReference="663"/> <!-- der(w_seat[5]) -->
    <InitialUnknown valueReference="664"/> <!-- der(w_seat[6]) -->
    <InitialUnknown valueReference="665"/> <!-- der(w_seat[7]) -->
    <InitialUnknown valueReference="666"/> <!-- der(w_seat[8]) -->
    <InitialUnknown valueReference="667"/> <!-- der(w_roll[1]) -->
    <InitialUnknown valueReference="668"/> <!-- der(w_roll[2]) -->
    <InitialUnknown valueReference="669"/> <!-- der(w_roll[3]) -->
    <InitialUnknown valueReference="670"/> <!-- der(w_roll[4]) -->
    <InitialUnknown valueReference="671"/> <!-- der(w_roll[5]) -->
    <InitialUnknown valueReference="672"/> <!-- der(w_roll[6]) -->
    <InitialUnknown valueReference="673"/> <!-- der(int_aw_z2) -->
    <InitialUnknown valueReference="674"/> <!-- der(int_aw_seat2) -->
    <InitialUnknown valueReference="675"/> <!-- der(int_aw_roll2) -->
    <InitialUnknown valueReference="676"/> <!-- der(int_aw_z4) -->
    <InitialUnknown valueReference="677"/> <!-- der(aw_z_ms_running) -->
    <InitialUnknown valueReference="501" dependencies="201 202 203 204 205 206 207 208 209 210"/> <!-- A -->
    <InitialUnknown valueReference="502" dependencies="201 202 203 204 207 208 209 210"/> <!-- B -->
    <InitialUnknown valueReference="503" dependencies="201 202 203 204 205 206 207 208 209 210"/> <!-- C -->
    <InitialUnknown valueReference="504" dependencies="201 202 203 204 207 208 209 210"/> <!-- D -->
    <InitialUnknown valueReference="505" dependencies="201 203 211"/> <!-- y0 -->
    <InitialUnknown valueReference="506" dependencies="201 202 203 204 205 206 207 208 209 210"/> <!-- omega_n -->
    <InitialUnknown valueReference="507" dependencies="201 202 203 204 205 206 207 208 209 210"/> <!-- zeta -->
    <EventIndicator valueReference="401"/> <!-- event_F_lin_l -->
    <EventIndicator valueReference="402"/> <!-- event_F_lin_r -->
    <EventIndicator valueReference="403"/> <!-- event_delta_t_l -->
    <EventIndicator valueReference="404"/> <!-- event_delta_t_r -->
    <EventIndicator valueReference="405"/> <!-- event_sigma_j_l -->
    <EventIndicator valueReference="406"/> <!-- event_sigma_j_r -->
    <EventIndicator valueReference="407"/> <!-- event_sigma_r_l -->
    <EventIndicator valueReference="408"/> <!-- event_sigma_r_r -->
  </ModelStructure>
</fmiModelDescription>
