<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadrotorPlant" instantiationToken="{3cd22407-feb2-8ab5-82ca-f4b86ff47148}" description="6-DOF quadrotor (paper eq. 1, Table 1): plus-configuration rotor mixing, gyroscopic term, linear drag, built-in and external disturbances, seeded sensor noise, ground contact; Co-Simulation by fixed-step RK4, Model Exchange with ground contact and the pitch limit as state events, profile jumps and sensor samples as time events" version="0.1.0" generationTool="fmi-cs (quadrotor FMUs, Rust)" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="QuadrotorPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="QuadrotorPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="2" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N.s2">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="N.m.s2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/s">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="N.s2" unit="N.s2"/>
    <Float64Type name="N.m.s2" unit="N.m.s2"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="kg/s" unit="kg/s"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages with status Warning (fmi2Warning, fmi3Warning)"/>
    <Category name="logStatusDiscard" description="Messages with status Discard (fmi2Discard, fmi3Discard)"/>
    <Category name="logStatusError" description="Messages with status Error (fmi2Error, fmi3Error)"/>
    <Category name="logFmiCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="All messages of every category"/>
    <Category name="logEvents" description="Ground-contact events: touchdown (inelastic landing) and lift-off"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="120" description="Simulation time (the end of the last completed step)" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="omega1" valueReference="0" description="Rotor 1 speed command (+x arm; clamped to [0, omega_max])" causality="input" variability="continuous" declaredType="rad/s" start="731.396797345863"/>
    <Float64 name="omega2" valueReference="1" description="Rotor 2 speed command (-y arm; clamped to [0, omega_max])" causality="input" variability="continuous" declaredType="rad/s" start="731.396797345863"/>
    <Float64 name="omega3" valueReference="2" description="Rotor 3 speed command (-x arm; clamped to [0, omega_max])" causality="input" variability="continuous" declaredType="rad/s" start="731.396797345863"/>
    <Float64 name="omega4" valueReference="3" description="Rotor 4 speed command (+y arm; clamped to [0, omega_max])" causality="input" variability="continuous" declaredType="rad/s" start="731.396797345863"/>
    <Float64 name="d_ext_x" valueReference="4" description="External x acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="m/s2" start="0"/>
    <Float64 name="d_ext_y" valueReference="5" description="External y acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="m/s2" start="0"/>
    <Float64 name="d_ext_z" valueReference="6" description="External z acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="m/s2" start="0"/>
    <Float64 name="d_ext_phi" valueReference="7" description="External roll angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="rad/s2" start="0"/>
    <Float64 name="d_ext_theta" valueReference="8" description="External pitch angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="rad/s2" start="0"/>
    <Float64 name="d_ext_psi" valueReference="9" description="External yaw angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous" declaredType="rad/s2" start="0"/>
    <Float64 name="x" valueReference="10" description="True position x (world frame)" causality="output" variability="continuous" declaredType="m" reinit="true"/>
    <Float64 name="y" valueReference="11" description="True position y (world frame)" causality="output" variability="continuous" declaredType="m" reinit="true"/>
    <Float64 name="z" valueReference="12" description="True position z (world frame, up; ground at z = 0)" causality="output" variability="continuous" declaredType="m" reinit="true"/>
    <Float64 name="vx" valueReference="13" description="True velocity dx/dt" causality="output" variability="continuous" declaredType="m/s" reinit="true"/>
    <Float64 name="vy" valueReference="14" description="True velocity dy/dt" causality="output" variability="continuous" declaredType="m/s" reinit="true"/>
    <Float64 name="vz" valueReference="15" description="True velocity dz/dt" causality="output" variability="continuous" declaredType="m/s" reinit="true"/>
    <Float64 name="phi" valueReference="16" description="True roll angle (ZYX Euler)" causality="output" variability="continuous" declaredType="rad" reinit="true"/>
    <Float64 name="theta" valueReference="17" description="True pitch angle (ZYX Euler)" causality="output" variability="continuous" declaredType="rad" reinit="true"/>
    <Float64 name="psi" valueReference="18" description="True yaw angle (ZYX Euler)" causality="output" variability="continuous" declaredType="rad" reinit="true"/>
    <Float64 name="phi_dot" valueReference="19" description="True roll-angle rate dphi/dt (Euler-angle rate)" causality="output" variability="continuous" declaredType="rad/s" reinit="true"/>
    <Float64 name="theta_dot" valueReference="20" description="True pitch-angle rate dtheta/dt (Euler-angle rate)" causality="output" variability="continuous" declaredType="rad/s" reinit="true"/>
    <Float64 name="psi_dot" valueReference="21" description="True yaw-angle rate dpsi/dt (Euler-angle rate)" causality="output" variability="continuous" declaredType="rad/s" reinit="true"/>
    <Float64 name="meas_x" valueReference="22" description="Measured x: true x + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="meas_y" valueReference="23" description="Measured y: true y + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="meas_z" valueReference="24" description="Measured z: true z + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="meas_phi" valueReference="25" description="Measured roll: true phi + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="meas_theta" valueReference="26" description="Measured pitch: true theta + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="meas_psi" valueReference="27" description="Measured yaw: true psi + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="d_x" valueReference="28" description="Total x disturbance now acting: dist_gain_x sin(0.1 t) + d_ext_x" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="d_y" valueReference="29" description="Total y disturbance now acting: dist_gain_y (1 for t &gt;= 50 s) + d_ext_y" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="d_z" valueReference="30" description="Total z disturbance now acting: dist_gain_z (0.1 + 0.01 t for t &lt; 100 s) + d_ext_z" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="d_phi" valueReference="31" description="Total roll disturbance now acting: dist_gain_phi N(0.75, var 0.1) held 15 s + d_ext_phi" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="d_theta" valueReference="32" description="Total pitch disturbance now acting: dist_gain_theta U[-0.5, 0.5] held 15 s + d_ext_theta" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="d_psi" valueReference="33" description="Total yaw disturbance now acting: dist_gain_psi band-limited white noise (power 0.05, Ts 1 s) + d_ext_psi" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="U_p" valueReference="34" description="Total thrust U_p = b (w1^2 + w2^2 + w3^2 + w4^2)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_phi" valueReference="35" description="Roll input U_phi = b (w4^2 - w2^2) (roll torque l U_phi)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_theta" valueReference="36" description="Pitch input U_theta = b (w3^2 - w1^2) (pitch torque l U_theta)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_psi" valueReference="37" description="Yaw torque U_psi = d (w1^2 - w2^2 + w3^2 - w4^2)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="Omega_r" valueReference="38" description="Residual rotor speed Omega_r = w1 - w2 + w3 - w4 (gyroscopic term)" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="f1" valueReference="39" description="Rotor 1 thrust b w1^2" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="f2" valueReference="40" description="Rotor 2 thrust b w2^2" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="f3" valueReference="41" description="Rotor 3 thrust b w3^2" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="f4" valueReference="42" description="Rotor 4 thrust b w4^2" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="tau1" valueReference="43" description="Rotor 1 reaction torque d w1^2" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="tau2" valueReference="44" description="Rotor 2 reaction torque d w2^2" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="tau3" valueReference="45" description="Rotor 3 reaction torque d w3^2" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="tau4" valueReference="46" description="Rotor 4 reaction torque d w4^2" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="mass" valueReference="47" description="Mass m (&gt; 0)" causality="parameter" variability="fixed" declaredType="kg" min="0" start="0.65"/>
    <Float64 name="arm_length" valueReference="48" description="Arm length l, centre of mass to rotor (&gt; 0)" causality="parameter" variability="fixed" declaredType="m" min="0" start="0.235"/>
    <Float64 name="thrust_coeff" valueReference="49" description="Thrust coefficient b (&gt; 0)" causality="parameter" variability="fixed" declaredType="N.s2" min="0" start="2.98e-6"/>
    <Float64 name="torque_coeff" valueReference="50" description="Drag (reaction torque) coefficient d (&gt; 0)" causality="parameter" variability="fixed" declaredType="N.m.s2" min="0" start="7.5e-7"/>
    <Float64 name="rotor_inertia" valueReference="51" description="Rotor inertia Jr (&gt;= 0)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="3.357e-5"/>
    <Float64 name="Ix" valueReference="52" description="Airframe inertia about x, roll (&gt; 0)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0075"/>
    <Float64 name="Iy" valueReference="53" description="Airframe inertia about y, pitch (&gt; 0)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0075"/>
    <Float64 name="Iz" valueReference="54" description="Airframe inertia about z, yaw (&gt; 0)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0013"/>
    <Float64 name="Ax" valueReference="55" description="Linear drag coefficient along x (&gt;= 0)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="Ay" valueReference="56" description="Linear drag coefficient along y (&gt;= 0)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="Az" valueReference="57" description="Linear drag coefficient along z (&gt;= 0)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="g" valueReference="58" description="Gravitational acceleration, acting in -z (&gt;= 0)" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="x0" valueReference="59" description="Initial x" causality="parameter" variability="fixed" declaredType="m" start="0"/>
    <Float64 name="y0" valueReference="60" description="Initial y" causality="parameter" variability="fixed" declaredType="m" start="2"/>
    <Float64 name="z0" valueReference="61" description="Initial z (0: on the ground; must be &gt;= 0 with ground_contact)" causality="parameter" variability="fixed" declaredType="m" start="0"/>
    <Float64 name="phi0" valueReference="62" description="Initial roll angle" causality="parameter" variability="fixed" declaredType="rad" start="0"/>
    <Float64 name="theta0" valueReference="63" description="Initial pitch angle" causality="parameter" variability="fixed" declaredType="rad" start="0"/>
    <Float64 name="psi0" valueReference="64" description="Initial yaw angle" causality="parameter" variability="fixed" declaredType="rad" start="0"/>
    <Float64 name="vx0" valueReference="65" description="Initial velocity dx/dt" causality="parameter" variability="fixed" declaredType="m/s" start="0"/>
    <Float64 name="vy0" valueReference="66" description="Initial velocity dy/dt" causality="parameter" variability="fixed" declaredType="m/s" start="0"/>
    <Float64 name="vz0" valueReference="67" description="Initial velocity dz/dt" causality="parameter" variability="fixed" declaredType="m/s" start="0"/>
    <Float64 name="phi_dot0" valueReference="68" description="Initial roll-angle rate" causality="parameter" variability="fixed" declaredType="rad/s" start="0"/>
    <Float64 name="theta_dot0" valueReference="69" description="Initial pitch-angle rate" causality="parameter" variability="fixed" declaredType="rad/s" start="0"/>
    <Float64 name="psi_dot0" valueReference="70" description="Initial yaw-angle rate" causality="parameter" variability="fixed" declaredType="rad/s" start="0"/>
    <Boolean name="disturbances" valueReference="71" description="Built-in disturbance profiles on (true) or off (false); the d_ext_* inputs act either way" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="dist_gain_x" valueReference="72" description="Scale of the built-in x profile sin(0.1 t)" causality="parameter" variability="tunable" start="1"/>
    <Float64 name="dist_gain_y" valueReference="73" description="Scale of the built-in y profile (step of 1 at t = 50 s)" causality="parameter" variability="tunable" start="1"/>
    <Float64 name="dist_gain_z" valueReference="74" description="Scale of the built-in z profile (ramp 0.1 + 0.01 t until t = 100 s)" causality="parameter" variability="tunable" start="1"/>
    <Float64 name="dist_gain_phi" valueReference="75" description="Scale of the built-in roll profile (Gaussian, mean 0.75, variance 0.1, held 15 s)" causality="parameter" variability="tunable" start="1"/>
    <Float64 name="dist_gain_theta" valueReference="76" description="Scale of the built-in pitch profile (uniform on [-0.5, 0.5], held 15 s)" causality="parameter" variability="tunable" start="1"/>
    <Float64 name="dist_gain_psi" valueReference="77" description="Scale of the built-in yaw profile (band-limited white noise, power 0.05, Ts 1 s)" causality="parameter" variability="tunable" start="1"/>
    <Int32 name="disturbance_seed" valueReference="78" description="Seed of the random disturbance profiles (one ChaCha8 stream per channel)" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="noise_std_pos" valueReference="79" description="Standard deviation of the position measurement noise" causality="parameter" variability="fixed" declaredType="m" min="0" start="0"/>
    <Float64 name="noise_std_att" valueReference="80" description="Standard deviation of the attitude measurement noise" causality="parameter" variability="fixed" declaredType="rad" min="0" start="0"/>
    <Int32 name="noise_seed" valueReference="81" description="Seed of the measurement noise (one ChaCha8 stream)" causality="parameter" variability="fixed" start="2"/>
    <Float64 name="omega_max" valueReference="82" description="Largest rotor speed the plant applies (inputs are clamped to [0, omega_max]; &gt; 0)" causality="parameter" variability="fixed" declaredType="rad/s" min="0" start="1500"/>
    <Boolean name="ground_contact" valueReference="83" description="Ground at z = 0: the vehicle rests on it and lands inelastically" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="max_internal_step" valueReference="84" description="Largest internal RK4 step (&gt; 0); steps also end at every disturbance jump" causality="parameter" variability="fixed" declaredType="s" min="0" start="0.001"/>
    <Boolean name="on_ground" valueReference="85" description="True while the vehicle is in contact with the ground (ground_contact on, z &lt;= 0, vz &lt;= 0)" causality="output" variability="discrete"/>
    <Float64 name="max_pitch" valueReference="86" description="Validity limit on |theta| (&gt; 0): a step that reaches it is discarded (fmi2Discard); pi/2 is the gimbal lock of the Euler angles of eq. 1, a larger value lets the equations run past it" causality="parameter" variability="fixed" declaredType="rad" min="0" start="1.5707963267948966"/>
    <Float64 name="omega1_applied" valueReference="87" description="Rotor 1 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega2_applied" valueReference="88" description="Rotor 2 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega3_applied" valueReference="89" description="Rotor 3 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega4_applied" valueReference="90" description="Rotor 4 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="motor_tau" valueReference="91" description="Rotor time constant tau (&gt;= 0): tau w&apos; = clamp(omega_cmd) - w; 0 applies the clamped command at once; rotors start at the clamped command of initialization" causality="parameter" variability="fixed" declaredType="s" min="0" start="0"/>
    <Int32 name="sensor_delay_samples" valueReference="92" description="Sensor delay in communication points (0..1000): meas_* at point k is the measurement taken at point k - N; the first measurement is repeated until N points exist" causality="parameter" variability="fixed" min="0" max="1000" start="0"/>
    <Float64 name="wind_x" valueReference="93" description="Wind velocity, x (inertial frame): the linear drag acts on vx - wind_x (0: still air, the paper&apos;s model)" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="wind_y" valueReference="94" description="Wind velocity, y (inertial frame): the linear drag acts on vy - wind_y" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="wind_z" valueReference="95" description="Wind velocity, z (inertial frame, up): the linear drag acts on vz - wind_z" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="omega1_rotor" valueReference="96" description="Rotor 1 speed state w1 of the lag tau w&apos; = clamp(omega1) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" reinit="true"/>
    <Float64 name="omega2_rotor" valueReference="97" description="Rotor 2 speed state w2 of the lag tau w&apos; = clamp(omega2) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" reinit="true"/>
    <Float64 name="omega3_rotor" valueReference="98" description="Rotor 3 speed state w3 of the lag tau w&apos; = clamp(omega3) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" reinit="true"/>
    <Float64 name="omega4_rotor" valueReference="99" description="Rotor 4 speed state w4 of the lag tau w&apos; = clamp(omega4) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" reinit="true"/>
    <Float64 name="der(phi)" valueReference="100" description="Roll-angle rate dphi/dt = phi_dot (eq. 1: x1&apos; = x2); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" derivative="16"/>
    <Float64 name="der(phi_dot)" valueReference="101" description="Roll angular acceleration (eq. 1: phi_ddot = theta_dot psi_dot (Iy - Iz)/Ix + theta_dot Omega_r Jr/Ix + (l/Ix) U_phi + d_phi); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="19"/>
    <Float64 name="der(theta)" valueReference="102" description="Pitch-angle rate dtheta/dt = theta_dot (eq. 1: x3&apos; = x4); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" derivative="17"/>
    <Float64 name="der(theta_dot)" valueReference="103" description="Pitch angular acceleration (eq. 1: theta_ddot = phi_dot psi_dot (Iz - Ix)/Iy - phi_dot Omega_r Jr/Iy + (l/Iy) U_theta + d_theta); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="20"/>
    <Float64 name="der(psi)" valueReference="104" description="Yaw-angle rate dpsi/dt = psi_dot (eq. 1: x5&apos; = x6); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s" initial="calculated" derivative="18"/>
    <Float64 name="der(psi_dot)" valueReference="105" description="Yaw angular acceleration (eq. 1: psi_ddot = phi_dot theta_dot (Ix - Iy)/Iz + U_psi/Iz + d_psi); 0 while resting on the ground" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="21"/>
    <Float64 name="der(x)" valueReference="106" description="Velocity dx/dt = vx (eq. 1: x7&apos; = x8); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s" initial="calculated" derivative="10"/>
    <Float64 name="der(vx)" valueReference="107" description="Acceleration x (eq. 1: x_ddot = (cos phi sin theta cos psi + sin phi sin psi) U_p/m - (Ax/m) (vx - wind_x) + d_x); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s2" initial="calculated" derivative="13"/>
    <Float64 name="der(y)" valueReference="108" description="Velocity dy/dt = vy (eq. 1: x9&apos; = x10); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s" initial="calculated" derivative="11"/>
    <Float64 name="der(vy)" valueReference="109" description="Acceleration y (eq. 1: y_ddot = (cos phi sin theta sin psi - sin phi cos psi) U_p/m - (Ay/m) (vy - wind_y) + d_y); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s2" initial="calculated" derivative="14"/>
    <Float64 name="der(z)" valueReference="110" description="Velocity dz/dt = vz (eq. 1: x11&apos; = x12); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s" initial="calculated" derivative="12"/>
    <Float64 name="der(vz)" valueReference="111" description="Acceleration z (eq. 1: z_ddot = (cos phi cos theta) U_p/m - g - (Az/m) (vz - wind_z) + d_z); 0 while resting on the ground" causality="local" variability="continuous" declaredType="m/s2" initial="calculated" derivative="15"/>
    <Float64 name="der(omega1_rotor)" valueReference="112" description="Rotor 1 acceleration (docs/model.md, Rotor dynamics: tau w1&apos; = clamp(omega1) - w1; 0 when motor_tau = 0)" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="96"/>
    <Float64 name="der(omega2_rotor)" valueReference="113" description="Rotor 2 acceleration (docs/model.md, Rotor dynamics: tau w2&apos; = clamp(omega2) - w2; 0 when motor_tau = 0)" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="97"/>
    <Float64 name="der(omega3_rotor)" valueReference="114" description="Rotor 3 acceleration (docs/model.md, Rotor dynamics: tau w3&apos; = clamp(omega3) - w3; 0 when motor_tau = 0)" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="98"/>
    <Float64 name="der(omega4_rotor)" valueReference="115" description="Rotor 4 acceleration (docs/model.md, Rotor dynamics: tau w4&apos; = clamp(omega4) - w4; 0 when motor_tau = 0)" causality="local" variability="continuous" declaredType="rad/s2" initial="calculated" derivative="99"/>
    <Float64 name="event_ground" valueReference="116" description="Ground contact: in flight z (touchdown when it reaches 0); on the ground the free vertical acceleration at rest, air-relative (lift-off when it becomes positive)" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="event_pitch_up" valueReference="117" description="Pitch validity: max_pitch - theta (the simulation terminates when it reaches 0)" causality="local" variability="continuous" declaredType="rad" initial="calculated"/>
    <Float64 name="event_pitch_down" valueReference="118" description="Pitch validity: max_pitch + theta (the simulation terminates when it reaches 0)" causality="local" variability="continuous" declaredType="rad" initial="calculated"/>
    <Float64 name="sensor_period" valueReference="119" description="Model Exchange only: the sensor&apos;s sample period (&gt; 0): with noise or a delay, meas_* are sampled at t0 + k sensor_period and held between samples (sensor_delay_samples counts samples); an ideal sensor is continuous. Co-Simulation samples at every communication point and ignores it" causality="parameter" variability="fixed" declaredType="s" min="0" start="0.001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies="10" dependenciesKind="dependent"/>
    <Output valueReference="23" dependencies="11" dependenciesKind="dependent"/>
    <Output valueReference="24" dependencies="12" dependenciesKind="dependent"/>
    <Output valueReference="25" dependencies="16" dependenciesKind="dependent"/>
    <Output valueReference="26" dependencies="17" dependenciesKind="dependent"/>
    <Output valueReference="27" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="28" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="29" dependencies="5" dependenciesKind="dependent"/>
    <Output valueReference="30" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="31" dependencies="7" dependenciesKind="dependent"/>
    <Output valueReference="32" dependencies="8" dependenciesKind="dependent"/>
    <Output valueReference="33" dependencies="9" dependenciesKind="dependent"/>
    <Output valueReference="34" dependencies="0 1 2 3 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="35" dependencies="1 3 97 99" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="36" dependencies="0 2 96 98" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="37" dependencies="0 1 2 3 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="38" dependencies="0 1 2 3 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="39" dependencies="0 96" dependenciesKind="dependent dependent"/>
    <Output valueReference="40" dependencies="1 97" dependenciesKind="dependent dependent"/>
    <Output valueReference="41" dependencies="2 98" dependenciesKind="dependent dependent"/>
    <Output valueReference="42" dependencies="3 99" dependenciesKind="dependent dependent"/>
    <Output valueReference="43" dependencies="0 96" dependenciesKind="dependent dependent"/>
    <Output valueReference="44" dependencies="1 97" dependenciesKind="dependent dependent"/>
    <Output valueReference="45" dependencies="2 98" dependenciesKind="dependent dependent"/>
    <Output valueReference="46" dependencies="3 99" dependenciesKind="dependent dependent"/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="87" dependencies="0 96" dependenciesKind="dependent dependent"/>
    <Output valueReference="88" dependencies="1 97" dependenciesKind="dependent dependent"/>
    <Output valueReference="89" dependencies="2 98" dependenciesKind="dependent dependent"/>
    <Output valueReference="90" dependencies="3 99" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="100" dependencies="19" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="101" dependencies="0 1 2 3 7 20 21 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="102" dependencies="20" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="103" dependencies="0 1 2 3 8 19 21 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="104" dependencies="21" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="105" dependencies="0 1 2 3 9 19 20 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="106" dependencies="13" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="107" dependencies="0 1 2 3 4 13 16 17 18 93 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="108" dependencies="14" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="109" dependencies="0 1 2 3 5 14 16 17 18 94 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="110" dependencies="15" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="111" dependencies="0 1 2 3 6 15 16 17 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="112" dependencies="0 96" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="113" dependencies="1 97" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="114" dependencies="2 98" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="115" dependencies="3 99" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <EventIndicator valueReference="116"/>
    <EventIndicator valueReference="117"/>
    <EventIndicator valueReference="118"/>
  </ModelStructure>
</fmiModelDescription>
