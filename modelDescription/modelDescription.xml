<?xml version="1.0" encoding="UTF-8"?>
<!-- The one place where the FMU's variables, value references, units and capabilities are written
     down. build.rs checks it and generates the Rust side from it; the packaged copy has @GUID@
     replaced by a hash of this file, so the GUID changes exactly when the interface does. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="HalfVehicleRoll"
  guid="@GUID@"
  description="4-DOF half-vehicle suspension of a Land Rover Defender 110 in the roll plane: body heave and roll over a rigid axle's heave and roll, driven by the road under the left and right tyre. Linear (piecewise linear with tyre lift-off or bump stops), integrated exactly over each communication step (Co-Simulation), or its exact right-hand side and Jacobians for the importer's solver (Model Exchange)."
  author="HalfVehicleRoll developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="written by hand; GUID filled in at build time by the HalfVehicleRoll workspace's model-description crate"
  variableNamingConvention="flat"
  numberOfEventIndicators="8">
  <!-- Model Exchange: the same library gives a solver the eight vehicle states' derivatives (A x +
       B u + e in the current mode), then the 27 comfort states' (the ISO 2631-1 filters and the
       integrals behind the comfort outputs), and their exact Jacobians; MTVV is the largest running
       r.m.s. at the solver's completed steps and events; its eight event indicators are the switching
       functions of the tyres and bump stops (docs/model.md, "Where the mode changes"). -->
  <ModelExchange
    modelIdentifier="HalfVehicleRoll"
    completedIntegratorStepNotNeeded="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"
    canNotUseMemoryManagementFunctions="true"/>
  <CoSimulation
    modelIdentifier="HalfVehicleRoll"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"
    canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/><DisplayUnit name="g" factor="0.10197162129779283"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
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
    <!-- The vibration dose value's unit (ISO 2631-1 Eq. 5): its exponent 7/4 of s is no integer,
         which BaseUnit requires, so the unit has none. -->
    <Unit name="m/s1.75"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that fail: bad arguments, wrong call order, invalid parameters"/>
    <Category name="logStatusWarning" description="Calls that succeed with a warning"/>
    <Category name="logCalls" description="Every FMI call with its arguments (a call illegal in the current state, or refused for a NULL or impossible array before its arguments are read, is reported under logStatusError instead)"/>
    <Category name="logEvents" description="Each switch of a tyre's contact or a bump stop, with its exact time: 't = 1.2345 s: left tyre contact -> air'"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.001"/>
  <!-- Values are in each variable's SI unit; displayUnit is how a tool shows it (roll in deg, travel
       in mm, accelerations in g). nominal is a variable's magnitude where it is far from 1: the order
       of its peaks on the study's three roads (docs/model.md) or of a parameter's default; c_t
       (default 0) takes about 5 % of the wheel hop's critical damping. -->
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="z0l" valueReference="1" causality="input" variability="continuous"
      description="Road height under the left tyre, z_0l">
      <Real unit="m" displayUnit="mm" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="z0r" valueReference="2" causality="input" variability="continuous"
      description="Road height under the right tyre, z_0r">
      <Real unit="m" displayUnit="mm" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="dz0l" valueReference="3" causality="input" variability="continuous"
      description="Road height rate under the left tyre, dz_0l/dt (drives tyre damping c_t)">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="dz0r" valueReference="4" causality="input" variability="continuous"
      description="Road height rate under the right tyre, dz_0r/dt (drives tyre damping c_t)">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="Fa_l" valueReference="5" causality="input" variability="continuous"
      description="Actuator force at the left spring (y = +d), positive pushing body up and axle down">
      <Real unit="N" nominal="5000" start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="Fa_r" valueReference="6" causality="input" variability="continuous"
      description="Actuator force at the right spring (y = -d), positive pushing body up and axle down">
      <Real unit="N" nominal="5000" start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="zv" valueReference="101" causality="output" variability="continuous"
      description="Body heave at the centre of gravity, z_v">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="zv_dot" valueReference="102" causality="output" variability="continuous"
      description="Body heave velocity, dz_v/dt">
      <Real derivative="7" unit="m/s"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="zv_ddot" valueReference="103" causality="output" variability="continuous"
      description="Body heave acceleration, d2z_v/dt2">
      <Real derivative="8" unit="m/s2" displayUnit="g" nominal="5"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="theta_v" valueReference="104" causality="output" variability="continuous"
      description="Body roll angle, theta_v (positive lifts the left side)">
      <Real unit="rad" displayUnit="deg" nominal="0.05"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="theta_v_dot" valueReference="105" causality="output" variability="continuous"
      description="Body roll rate, dtheta_v/dt">
      <Real derivative="10" unit="rad/s" displayUnit="deg/s" nominal="0.3"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="theta_v_ddot" valueReference="106" causality="output" variability="continuous"
      description="Body roll acceleration, d2theta_v/dt2">
      <Real derivative="11" unit="rad/s2" displayUnit="deg/s2" nominal="5"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="za" valueReference="107" causality="output" variability="continuous"
      description="Axle heave, z_a">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="za_dot" valueReference="108" causality="output" variability="continuous"
      description="Axle heave velocity, dz_a/dt">
      <Real derivative="13" unit="m/s"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="za_ddot" valueReference="109" causality="output" variability="continuous"
      description="Axle heave acceleration, d2z_a/dt2">
      <Real derivative="14" unit="m/s2" displayUnit="g" nominal="30"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="theta_a" valueReference="110" causality="output" variability="continuous"
      description="Axle roll angle, theta_a">
      <Real unit="rad" displayUnit="deg" nominal="0.05"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="theta_a_dot" valueReference="111" causality="output" variability="continuous"
      description="Axle roll rate, dtheta_a/dt">
      <Real derivative="16" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="theta_a_ddot" valueReference="112" causality="output" variability="continuous"
      description="Axle roll acceleration, d2theta_a/dt2">
      <Real derivative="17" unit="rad/s2" displayUnit="deg/s2" nominal="100"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="f1" valueReference="113" causality="output" variability="continuous"
      description="Ride comfort f1 = |d2z_v/dt2|">
      <Real unit="m/s2" displayUnit="g" nominal="5"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="f2l" valueReference="114" causality="output" variability="continuous"
      description="Road holding, left f2l = |z_a - z_0l|">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="f2r" valueReference="115" causality="output" variability="continuous"
      description="Road holding, right f2r = |z_a - z_0r|">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="f3" valueReference="116" causality="output" variability="continuous"
      description="Suspension working space f3 = |z_v - z_a|">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="f4" valueReference="117" causality="output" variability="continuous"
      description="Body roll f4 = |theta_v|">
      <Real unit="rad" displayUnit="deg" nominal="0.05"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="spring_defl_l" valueReference="118" causality="output" variability="continuous"
      description="Left spring deflection z_v + d theta_v - z_a - d theta_a (positive: extension)">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="spring_defl_r" valueReference="119" causality="output" variability="continuous"
      description="Right spring deflection z_v - d theta_v - z_a + d theta_a (positive: extension)">
      <Real unit="m" displayUnit="mm" nominal="0.05"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="Fs_l" valueReference="120" causality="output" variability="continuous"
      description="Left suspension force on the body F_s,l, spring, damper and actuator (positive: pushes body up)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="Fs_r" valueReference="121" causality="output" variability="continuous"
      description="Right suspension force on the body F_s,r, spring, damper and actuator (positive: pushes body up)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="Ft_l" valueReference="122" causality="output" variability="continuous"
      description="Left dynamic tyre force F_t,l = k_t (z_0l - z_a - b theta_a) + c_t (dz_0l - dz_a - b dtheta_a) (positive: pushes axle up)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="Ft_r" valueReference="123" causality="output" variability="continuous"
      description="Right dynamic tyre force F_t,r = k_t (z_0r - z_a + b theta_a) + c_t (dz_0r - dz_a + b dtheta_a) (positive: pushes axle up)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="Fz_l" valueReference="124" causality="output" variability="continuous"
      description="Total vertical load of the left tyre F_z,l = F_s + F_t,l, F_s = (m_v + m_a) g / 2 the static load (0 off the road with tyre_lift_off; may go negative, outside the model's validity, without)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="Fz_r" valueReference="125" causality="output" variability="continuous"
      description="Total vertical load of the right tyre F_z,r = F_s + F_t,r">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="LTR" valueReference="126" causality="output" variability="continuous"
      description="Load transfer ratio (F_z,l - F_z,r)/(F_z,l + F_z,r), the roll-plane rollover index: +-1 when one wheel carries everything (0 when neither carries a load)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="Fstop_l" valueReference="127" causality="output" variability="continuous"
      description="Left bump-stop force on the body F_stop,l (positive: pushes body up; 0 off the stops, and always with k_stop = 0)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="Fstop_r" valueReference="128" causality="output" variability="continuous"
      description="Right bump-stop force on the body F_stop,r (positive: pushes body up)">
      <Real unit="N" nominal="10000"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="contact_l" valueReference="129" causality="output" variability="discrete"
      description="Whether the left wheel is on the road: with tyre_lift_off its contact state; without, whether its load F_z,l is >= 0 (false: the linear tyre pulls, outside the model's validity)">
      <Boolean/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="contact_r" valueReference="130" causality="output" variability="discrete"
      description="Whether the right wheel is on the road (as contact_l)">
      <Boolean/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="aw_z" valueReference="131" causality="output" variability="continuous"
      description="ISO 2631-1 Wk-weighted vertical acceleration of the body at its centre, a_w,z = Wk(d2z_v/dt2)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="aw_seat" valueReference="132" causality="output" variability="continuous"
      description="ISO 2631-1 Wk-weighted vertical acceleration at the seat, Wk(d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="aw_roll" valueReference="133" causality="output" variability="continuous"
      description="ISO 2631-1 We-weighted roll acceleration of the body, We(d2theta_v/dt2)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="aw_z_rms" valueReference="134" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_z since the start time, sqrt(integral of aw_z^2 dt / (t - t_start)) (ISO 2631-1 Eq. 1; 0 at the start)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="aw_seat_rms" valueReference="135" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_seat since the start time (0 at the start)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="aw_roll_rms" valueReference="136" causality="output" variability="continuous"
      description="Overall r.m.s. of aw_roll since the start time (0 at the start)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="aw_z_running_rms" valueReference="137" causality="output" variability="continuous"
      description="Running r.m.s. of aw_z by ISO 2631-1 Eq. 3, exponential averaging with tau = 1 s">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="aw_z_mtvv" valueReference="138" causality="output" variability="continuous"
      description="Maximum transient vibration value of aw_z: the largest aw_z_running_rms since the start time (ISO 2631-1 Eq. 4; located inside steps in Co-Simulation, in Model Exchange the largest at the points the solver accepts and at events)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="vdv_z" valueReference="139" causality="output" variability="continuous"
      description="Vibration dose value of aw_z since the start time, (integral of aw_z^4 dt)^(1/4) (ISO 2631-1 Eq. 5)">
      <Real unit="m/s1.75"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="m_v" valueReference="201" causality="parameter" variability="tunable" initial="exact"
      description="Sprung (body) mass m_v">
      <Real unit="kg" nominal="2000" start="2125"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="I_vx" valueReference="202" causality="parameter" variability="tunable" initial="exact"
      description="Sprung-mass roll inertia I_vx">
      <Real unit="kg.m2" nominal="700" start="744"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="m_a" valueReference="203" causality="parameter" variability="tunable" initial="exact"
      description="Unsprung mass (axle with two wheels) m_a">
      <Real unit="kg" nominal="200" start="232"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="I_ax" valueReference="204" causality="parameter" variability="tunable" initial="exact"
      description="Unsprung-mass roll inertia I_ax">
      <Real unit="kg.m2" nominal="50" start="45.08"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="k" valueReference="205" causality="parameter" variability="tunable" initial="exact"
      description="Suspension spring stiffness k, each side">
      <Real unit="N/m" nominal="50000" start="55000"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="c" valueReference="206" causality="parameter" variability="tunable" initial="exact"
      description="Suspension damping c, each side">
      <Real unit="N.s/m" nominal="5000" start="5700"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="k_t" valueReference="207" causality="parameter" variability="tunable" initial="exact"
      description="Tyre stiffness k_t, each side">
      <Real unit="N/m" nominal="200000" start="200000"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="c_t" valueReference="208" causality="parameter" variability="tunable" initial="exact"
      description="Tyre damping c_t, each side">
      <Real unit="N.s/m" nominal="500" start="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="d" valueReference="209" causality="parameter" variability="tunable" initial="exact"
      description="Half the lateral distance between the spring/damper units d (not published by the study: chosen to match its roll amplitude)">
      <Real unit="m" nominal="0.5" start="0.47"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="b" valueReference="210" causality="parameter" variability="tunable" initial="exact"
      description="Half track, half the lateral distance between the tyre contact points b (half of the Defender 110's 1.486 m track)">
      <Real unit="m" nominal="0.7" start="0.743"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="g" valueReference="211" causality="parameter" variability="tunable" initial="exact"
      description="Gravitational acceleration g, for the static tyre loads F_s = (m_v + m_a) g / 2">
      <Real unit="m/s2" nominal="10" start="9.81"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="k_stop" valueReference="212" causality="parameter" variability="tunable" initial="exact"
      description="Bump-stop stiffness k_stop, each side, in parallel with the spring beyond a clearance (0: no bump stops)">
      <Real unit="N/m" nominal="100000" start="0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="clearance_jounce" valueReference="213" causality="parameter" variability="tunable" initial="exact"
      description="Jounce clearance s_j: the suspension compression from the static position at which the jounce stop is met">
      <Real unit="m" displayUnit="mm" nominal="0.1" start="0.1"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="clearance_rebound" valueReference="214" causality="parameter" variability="tunable" initial="exact"
      description="Rebound clearance s_r: the suspension extension from the static position at which the rebound stop is met">
      <Real unit="m" displayUnit="mm" nominal="0.1" start="0.1"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="tyre_lift_off" valueReference="215" causality="parameter" variability="fixed" initial="exact"
      description="Whether a tyre lifts off the road instead of pulling the wheel down (false: the study's linear tyre)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="y_seat" valueReference="216" causality="parameter" variability="tunable" initial="exact"
      description="Lateral offset y_seat of the seat whose weighted acceleration is aw_seat, from the body's centre (positive toward the left wheel, as y; |y_seat| at most 10 m)">
      <Real unit="m" nominal="0.5" start="0.4"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="zv_start" valueReference="301" causality="parameter" variability="fixed" initial="exact"
      description="Initial body heave z_v(0), deviation from static equilibrium">
      <Real unit="m" displayUnit="mm" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="theta_v_start" valueReference="302" causality="parameter" variability="fixed" initial="exact"
      description="Initial body roll theta_v(0)">
      <Real unit="rad" displayUnit="deg" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="za_start" valueReference="303" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle heave z_a(0)">
      <Real unit="m" displayUnit="mm" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="theta_a_start" valueReference="304" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle roll theta_a(0)">
      <Real unit="rad" displayUnit="deg" nominal="0.05" start="0"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="zv_dot_start" valueReference="305" causality="parameter" variability="fixed" initial="exact"
      description="Initial body heave velocity dz_v/dt(0)">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="theta_v_dot_start" valueReference="306" causality="parameter" variability="fixed" initial="exact"
      description="Initial body roll rate dtheta_v/dt(0)">
      <Real unit="rad/s" displayUnit="deg/s" nominal="0.3" start="0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="za_dot_start" valueReference="307" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle heave velocity dz_a/dt(0)">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="theta_a_dot_start" valueReference="308" causality="parameter" variability="fixed" initial="exact"
      description="Initial axle roll rate dtheta_a/dt(0)">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- Model Exchange's comfort states after the vehicle's eight (docs/model.md, "Comfort in Model
         Exchange"): the weighting filters' states and the integrals behind the comfort outputs. -->
    <!-- 70 -->
    <ScalarVariable name="w_z[1]" valueReference="601" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 1 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="w_z[2]" valueReference="602" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 2 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="w_z[3]" valueReference="603" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 3 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="w_z[4]" valueReference="604" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 4 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="w_z[5]" valueReference="605" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 5 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="w_z[6]" valueReference="606" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 6 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="w_z[7]" valueReference="607" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 7 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="w_z[8]" valueReference="608" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 8 of 8 for aw_z, driven by d2z_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="w_seat[1]" valueReference="609" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 1 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="w_seat[2]" valueReference="610" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 2 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="w_seat[3]" valueReference="611" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 3 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="w_seat[4]" valueReference="612" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 4 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="w_seat[5]" valueReference="613" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 5 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="w_seat[6]" valueReference="614" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 6 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="w_seat[7]" valueReference="615" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 7 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="w_seat[8]" valueReference="616" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 Wk filter state 8 of 8 for aw_seat, driven by d2z_v/dt2 + y_seat d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="w_roll[1]" valueReference="617" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 1 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="w_roll[2]" valueReference="618" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 2 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="w_roll[3]" valueReference="619" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 3 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="w_roll[4]" valueReference="620" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 4 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="w_roll[5]" valueReference="621" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 5 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="w_roll[6]" valueReference="622" causality="local" variability="continuous" initial="exact"
      description="ISO 2631-1 We filter state 6 of 6 for aw_roll, driven by d2theta_v/dt2 (its cascade of second-order sections scales each state as the filter input); Model Exchange continuous state, in Co-Simulation integrated exactly inside the FMU">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="int_aw_z2" valueReference="623" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_z^2 dt since the start time (aw_z_rms = sqrt(int_aw_z2 / (t - t_start)))">
      <Real unit="m2/s3" start="0"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="int_aw_seat2" valueReference="624" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_seat^2 dt since the start time">
      <Real unit="m2/s3" start="0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="int_aw_roll2" valueReference="625" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_roll^2 dt since the start time">
      <Real unit="rad2/s3" start="0"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="int_aw_z4" valueReference="626" causality="local" variability="continuous" initial="exact"
      description="Integral of aw_z^4 dt since the start time (vdv_z = int_aw_z4^(1/4))">
      <Real unit="m4/s7" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="aw_z_ms_running" valueReference="627" causality="local" variability="continuous" initial="exact"
      description="Running mean square m of aw_z by ISO 2631-1 Eq. 3, dm/dt = (aw_z^2 - m)/tau with tau = 1 s (aw_z_running_rms = sqrt(m))">
      <Real unit="m2/s4" start="0"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="der(w_z[1])" valueReference="651" causality="local" variability="continuous"
      description="Time derivative of w_z[1]: row 1 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="70" unit="m/s3"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="der(w_z[2])" valueReference="652" causality="local" variability="continuous"
      description="Time derivative of w_z[2]: row 2 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="71" unit="m/s3"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="der(w_z[3])" valueReference="653" causality="local" variability="continuous"
      description="Time derivative of w_z[3]: row 3 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="72" unit="m/s3"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="der(w_z[4])" valueReference="654" causality="local" variability="continuous"
      description="Time derivative of w_z[4]: row 4 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="73" unit="m/s3"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="der(w_z[5])" valueReference="655" causality="local" variability="continuous"
      description="Time derivative of w_z[5]: row 5 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="74" unit="m/s3"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="der(w_z[6])" valueReference="656" causality="local" variability="continuous"
      description="Time derivative of w_z[6]: row 6 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="75" unit="m/s3"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="der(w_z[7])" valueReference="657" causality="local" variability="continuous"
      description="Time derivative of w_z[7]: row 7 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="76" unit="m/s3"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="der(w_z[8])" valueReference="658" causality="local" variability="continuous"
      description="Time derivative of w_z[8]: row 8 of the Wk realization, a w + b (d2z_v/dt2)">
      <Real derivative="77" unit="m/s3"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="der(w_seat[1])" valueReference="659" causality="local" variability="continuous"
      description="Time derivative of w_seat[1]: row 1 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="78" unit="m/s3"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="der(w_seat[2])" valueReference="660" causality="local" variability="continuous"
      description="Time derivative of w_seat[2]: row 2 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="79" unit="m/s3"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="der(w_seat[3])" valueReference="661" causality="local" variability="continuous"
      description="Time derivative of w_seat[3]: row 3 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="80" unit="m/s3"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="der(w_seat[4])" valueReference="662" causality="local" variability="continuous"
      description="Time derivative of w_seat[4]: row 4 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="81" unit="m/s3"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="der(w_seat[5])" valueReference="663" causality="local" variability="continuous"
      description="Time derivative of w_seat[5]: row 5 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="82" unit="m/s3"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="der(w_seat[6])" valueReference="664" causality="local" variability="continuous"
      description="Time derivative of w_seat[6]: row 6 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="83" unit="m/s3"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="der(w_seat[7])" valueReference="665" causality="local" variability="continuous"
      description="Time derivative of w_seat[7]: row 7 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="84" unit="m/s3"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="der(w_seat[8])" valueReference="666" causality="local" variability="continuous"
      description="Time derivative of w_seat[8]: row 8 of the Wk realization, a w + b (d2z_v/dt2 + y_seat d2theta_v/dt2)">
      <Real derivative="85" unit="m/s3"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="der(w_roll[1])" valueReference="667" causality="local" variability="continuous"
      description="Time derivative of w_roll[1]: row 1 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="86" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="der(w_roll[2])" valueReference="668" causality="local" variability="continuous"
      description="Time derivative of w_roll[2]: row 2 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="87" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="der(w_roll[3])" valueReference="669" causality="local" variability="continuous"
      description="Time derivative of w_roll[3]: row 3 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="88" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="der(w_roll[4])" valueReference="670" causality="local" variability="continuous"
      description="Time derivative of w_roll[4]: row 4 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="89" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="der(w_roll[5])" valueReference="671" causality="local" variability="continuous"
      description="Time derivative of w_roll[5]: row 5 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="90" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="der(w_roll[6])" valueReference="672" causality="local" variability="continuous"
      description="Time derivative of w_roll[6]: row 6 of the We realization, a w + b (d2theta_v/dt2)">
      <Real derivative="91" unit="rad/s3"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="der(int_aw_z2)" valueReference="673" causality="local" variability="continuous"
      description="Time derivative of int_aw_z2, aw_z^2">
      <Real derivative="92" unit="m2/s4"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="der(int_aw_seat2)" valueReference="674" causality="local" variability="continuous"
      description="Time derivative of int_aw_seat2, aw_seat^2">
      <Real derivative="93" unit="m2/s4"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="der(int_aw_roll2)" valueReference="675" causality="local" variability="continuous"
      description="Time derivative of int_aw_roll2, aw_roll^2">
      <Real derivative="94" unit="rad2/s4"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="der(int_aw_z4)" valueReference="676" causality="local" variability="continuous"
      description="Time derivative of int_aw_z4, aw_z^4">
      <Real derivative="95" unit="m4/s8"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="der(aw_z_ms_running)" valueReference="677" causality="local" variability="continuous"
      description="Time derivative of aw_z_ms_running, (aw_z^2 - m)/tau">
      <Real derivative="96" unit="m2/s5"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="comfort" valueReference="217" causality="parameter" variability="fixed" initial="exact"
      description="Whether the ISO 2631-1 comfort outputs (aw_z ... vdv_z) are computed (false: they stay 0, Model Exchange's comfort states do not move, and a Co-Simulation step costs the vehicle's alone: a third of the time at 1 ms, far less for a long step)">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="7"/> <!-- zv -->
      <Unknown index="8" dependencies="8"/> <!-- zv_dot -->
      <Unknown index="9" dependencies="5 6 7 8 10 13 14 16"/> <!-- zv_ddot -->
      <Unknown index="10" dependencies="10"/> <!-- theta_v -->
      <Unknown index="11" dependencies="11"/> <!-- theta_v_dot -->
      <Unknown index="12" dependencies="5 6 7 10 11 13 16 17"/> <!-- theta_v_ddot -->
      <Unknown index="13" dependencies="13"/> <!-- za -->
      <Unknown index="14" dependencies="14"/> <!-- za_dot -->
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 10 13 14 16 17"/> <!-- za_ddot -->
      <Unknown index="16" dependencies="16"/> <!-- theta_a -->
      <Unknown index="17" dependencies="17"/> <!-- theta_a_dot -->
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 10 11 13 14 16 17"/> <!-- theta_a_ddot -->
      <Unknown index="19" dependencies="5 6 7 8 10 13 14 16"/> <!-- f1 -->
      <Unknown index="20" dependencies="1 13"/> <!-- f2l -->
      <Unknown index="21" dependencies="2 13"/> <!-- f2r -->
      <Unknown index="22" dependencies="7 13"/> <!-- f3 -->
      <Unknown index="23" dependencies="10"/> <!-- f4 -->
      <Unknown index="24" dependencies="7 10 13 16"/> <!-- spring_defl_l -->
      <Unknown index="25" dependencies="7 10 13 16"/> <!-- spring_defl_r -->
      <Unknown index="26" dependencies="5 7 8 10 11 13 14 16 17"/> <!-- Fs_l -->
      <Unknown index="27" dependencies="6 7 8 10 11 13 14 16 17"/> <!-- Fs_r -->
      <Unknown index="28" dependencies="1 3 13 14 16 17"/> <!-- Ft_l -->
      <Unknown index="29" dependencies="2 4 13 14 16 17"/> <!-- Ft_r -->
      <Unknown index="30" dependencies="1 3 13 14 16 17"/> <!-- Fz_l -->
      <Unknown index="31" dependencies="2 4 13 14 16 17"/> <!-- Fz_r -->
      <Unknown index="32" dependencies="1 2 3 4 13 14 16 17"/> <!-- LTR -->
      <Unknown index="33" dependencies="7 10 13 16"/> <!-- Fstop_l -->
      <Unknown index="34" dependencies="7 10 13 16"/> <!-- Fstop_r -->
      <Unknown index="35" dependencies="1 3 13 14 16 17"/> <!-- contact_l -->
      <Unknown index="36" dependencies="2 4 13 14 16 17"/> <!-- contact_r -->
      <Unknown index="37" dependencies="74 75 76 77"/> <!-- aw_z -->
      <Unknown index="38" dependencies="82 83 84 85"/> <!-- aw_seat -->
      <Unknown index="39" dependencies="90 91"/> <!-- aw_roll -->
      <Unknown index="40" dependencies="92"/> <!-- aw_z_rms -->
      <Unknown index="41" dependencies="93"/> <!-- aw_seat_rms -->
      <Unknown index="42" dependencies="94"/> <!-- aw_roll_rms -->
      <Unknown index="43" dependencies="96"/> <!-- aw_z_running_rms -->
      <Unknown index="44" dependencies=""/> <!-- aw_z_mtvv -->
      <Unknown index="45" dependencies="95"/> <!-- vdv_z -->
    </Outputs>
    <Derivatives>
      <Unknown index="8" dependencies="8"/> <!-- zv_dot -->
      <Unknown index="11" dependencies="11"/> <!-- theta_v_dot -->
      <Unknown index="14" dependencies="14"/> <!-- za_dot -->
      <Unknown index="17" dependencies="17"/> <!-- theta_a_dot -->
      <Unknown index="9" dependencies="5 6 7 8 10 13 14 16"/> <!-- zv_ddot -->
      <Unknown index="12" dependencies="5 6 7 10 11 13 16 17"/> <!-- theta_v_ddot -->
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 10 13 14 16 17"/> <!-- za_ddot -->
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 10 11 13 14 16 17"/> <!-- theta_a_ddot -->
      <Unknown index="97" dependencies="71"/> <!-- der(w_z[1]) -->
      <Unknown index="98" dependencies="5 6 7 8 10 13 14 16 70 71"/> <!-- der(w_z[2]) -->
      <Unknown index="99" dependencies="73"/> <!-- der(w_z[3]) -->
      <Unknown index="100" dependencies="5 6 7 8 10 13 14 16 70 71 72 73"/> <!-- der(w_z[4]) -->
      <Unknown index="101" dependencies="75"/> <!-- der(w_z[5]) -->
      <Unknown index="102" dependencies="72 74 75"/> <!-- der(w_z[6]) -->
      <Unknown index="103" dependencies="77"/> <!-- der(w_z[7]) -->
      <Unknown index="104" dependencies="74 75 76 77"/> <!-- der(w_z[8]) -->
      <Unknown index="105" dependencies="79"/> <!-- der(w_seat[1]) -->
      <Unknown index="106" dependencies="5 6 7 8 10 11 13 14 16 17 78 79"/> <!-- der(w_seat[2]) -->
      <Unknown index="107" dependencies="81"/> <!-- der(w_seat[3]) -->
      <Unknown index="108" dependencies="5 6 7 8 10 11 13 14 16 17 78 79 80 81"/> <!-- der(w_seat[4]) -->
      <Unknown index="109" dependencies="83"/> <!-- der(w_seat[5]) -->
      <Unknown index="110" dependencies="80 82 83"/> <!-- der(w_seat[6]) -->
      <Unknown index="111" dependencies="85"/> <!-- der(w_seat[7]) -->
      <Unknown index="112" dependencies="82 83 84 85"/> <!-- der(w_seat[8]) -->
      <Unknown index="113" dependencies="87"/> <!-- der(w_roll[1]) -->
      <Unknown index="114" dependencies="5 6 7 10 11 13 16 17 86 87"/> <!-- der(w_roll[2]) -->
      <Unknown index="115" dependencies="89"/> <!-- der(w_roll[3]) -->
      <Unknown index="116" dependencies="5 6 7 10 11 13 16 17 86 87 88 89"/> <!-- der(w_roll[4]) -->
      <Unknown index="117" dependencies="91"/> <!-- der(w_roll[5]) -->
      <Unknown index="118" dependencies="88 90 91"/> <!-- der(w_roll[6]) -->
      <Unknown index="119" dependencies="74 75 76 77"/> <!-- der(int_aw_z2) -->
      <Unknown index="120" dependencies="82 83 84 85"/> <!-- der(int_aw_seat2) -->
      <Unknown index="121" dependencies="90 91"/> <!-- der(int_aw_roll2) -->
      <Unknown index="122" dependencies="74 75 76 77"/> <!-- der(int_aw_z4) -->
      <Unknown index="123" dependencies="74 75 76 77 96"/> <!-- der(aw_z_ms_running) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="7"/> <!-- zv -->
      <Unknown index="8"/> <!-- zv_dot -->
      <Unknown index="9"/> <!-- zv_ddot -->
      <Unknown index="10"/> <!-- theta_v -->
      <Unknown index="11"/> <!-- theta_v_dot -->
      <Unknown index="12"/> <!-- theta_v_ddot -->
      <Unknown index="13"/> <!-- za -->
      <Unknown index="14"/> <!-- za_dot -->
      <Unknown index="15"/> <!-- za_ddot -->
      <Unknown index="16"/> <!-- theta_a -->
      <Unknown index="17"/> <!-- theta_a_dot -->
      <Unknown index="18"/> <!-- theta_a_ddot -->
      <Unknown index="19"/> <!-- f1 -->
      <Unknown index="20"/> <!-- f2l -->
      <Unknown index="21"/> <!-- f2r -->
      <Unknown index="22"/> <!-- f3 -->
      <Unknown index="23"/> <!-- f4 -->
      <Unknown index="24"/> <!-- spring_defl_l -->
      <Unknown index="25"/> <!-- spring_defl_r -->
      <Unknown index="26"/> <!-- Fs_l -->
      <Unknown index="27"/> <!-- Fs_r -->
      <Unknown index="28"/> <!-- Ft_l -->
      <Unknown index="29"/> <!-- Ft_r -->
      <Unknown index="30"/> <!-- Fz_l -->
      <Unknown index="31"/> <!-- Fz_r -->
      <Unknown index="32"/> <!-- LTR -->
      <Unknown index="33"/> <!-- Fstop_l -->
      <Unknown index="34"/> <!-- Fstop_r -->
      <Unknown index="35"/> <!-- contact_l -->
      <Unknown index="36"/> <!-- contact_r -->
      <Unknown index="37"/> <!-- aw_z -->
      <Unknown index="38"/> <!-- aw_seat -->
      <Unknown index="39"/> <!-- aw_roll -->
      <Unknown index="40"/> <!-- aw_z_rms -->
      <Unknown index="41"/> <!-- aw_seat_rms -->
      <Unknown index="42"/> <!-- aw_roll_rms -->
      <Unknown index="43"/> <!-- aw_z_running_rms -->
      <Unknown index="44"/> <!-- aw_z_mtvv -->
      <Unknown index="45"/> <!-- vdv_z -->
      <Unknown index="97"/> <!-- der(w_z[1]) -->
      <Unknown index="98"/> <!-- der(w_z[2]) -->
      <Unknown index="99"/> <!-- der(w_z[3]) -->
      <Unknown index="100"/> <!-- der(w_z[4]) -->
      <Unknown index="101"/> <!-- der(w_z[5]) -->
      <Unknown index="102"/> <!-- der(w_z[6]) -->
      <Unknown index="103"/> <!-- der(w_z[7]) -->
      <Unknown index="104"/> <!-- der(w_z[8]) -->
      <Unknown index="105"/> <!-- der(w_seat[1]) -->
      <Unknown index="106"/> <!-- der(w_seat[2]) -->
      <Unknown index="107"/> <!-- der(w_seat[3]) -->
      <Unknown index="108"/> <!-- der(w_seat[4]) -->
      <Unknown index="109"/> <!-- der(w_seat[5]) -->
      <Unknown index="110"/> <!-- der(w_seat[6]) -->
      <Unknown index="111"/> <!-- der(w_seat[7]) -->
      <Unknown index="112"/> <!-- der(w_seat[8]) -->
      <Unknown index="113"/> <!-- der(w_roll[1]) -->
      <Unknown index="114"/> <!-- der(w_roll[2]) -->
      <Unknown index="115"/> <!-- der(w_roll[3]) -->
      <Unknown index="116"/> <!-- der(w_roll[4]) -->
      <Unknown index="117"/> <!-- der(w_roll[5]) -->
      <Unknown index="118"/> <!-- der(w_roll[6]) -->
      <Unknown index="119"/> <!-- der(int_aw_z2) -->
      <Unknown index="120"/> <!-- der(int_aw_seat2) -->
      <Unknown index="121"/> <!-- der(int_aw_roll2) -->
      <Unknown index="122"/> <!-- der(int_aw_z4) -->
      <Unknown index="123"/> <!-- der(aw_z_ms_running) -->
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
