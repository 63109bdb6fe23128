<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadrotorPlant" guid="{16004ae2-b9e2-51ea-0325-fcfe31fb1dba}" description="6-DOF quadrotor (paper eq. 1, Table 1): plus-configuration rotor mixing, gyroscopic term, linear drag, built-in and external disturbances, seeded sensor noise, ground contact; Co-Simulation by fixed-step RK4, Model Exchange with ground contact and the pitch limit as state events, profile jumps and sensor samples as time events" author="" version="0.1.0" generationTool="fmi-cs (quadrotor FMUs, Rust)" variableNamingConvention="flat" numberOfEventIndicators="3">
  <ModelExchange modelIdentifier="QuadrotorPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="QuadrotorPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="2" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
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
    <ScalarVariable name="omega1" valueReference="0" description="Rotor 1 speed command (+x arm; clamped to [0, omega_max])" causality="input" variability="continuous">
      <Real unit="rad/s" start="731.396797345863"/>
    </ScalarVariable>
    <ScalarVariable name="omega2" valueReference="1" description="Rotor 2 speed command (-y arm; clamped to [0, omega_max])" causality="input" variability="continuous">
      <Real unit="rad/s" start="731.396797345863"/>
    </ScalarVariable>
    <ScalarVariable name="omega3" valueReference="2" description="Rotor 3 speed command (-x arm; clamped to [0, omega_max])" causality="input" variability="continuous">
      <Real unit="rad/s" start="731.396797345863"/>
    </ScalarVariable>
    <ScalarVariable name="omega4" valueReference="3" description="Rotor 4 speed command (+y arm; clamped to [0, omega_max])" causality="input" variability="continuous">
      <Real unit="rad/s" start="731.396797345863"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_x" valueReference="4" description="External x acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_y" valueReference="5" description="External y acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_z" valueReference="6" description="External z acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_phi" valueReference="7" description="External roll angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_theta" valueReference="8" description="External pitch angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext_psi" valueReference="9" description="External yaw angular-acceleration disturbance, added to the built-in profile" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="10" description="True position x (world frame)" causality="output" variability="continuous">
      <Real unit="m" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="11" description="True position y (world frame)" causality="output" variability="continuous">
      <Real unit="m" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="12" description="True position z (world frame, up; ground at z = 0)" causality="output" variability="continuous">
      <Real unit="m" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="vx" valueReference="13" description="True velocity dx/dt" causality="output" variability="continuous">
      <Real unit="m/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="vy" valueReference="14" description="True velocity dy/dt" causality="output" variability="continuous">
      <Real unit="m/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="vz" valueReference="15" description="True velocity dz/dt" causality="output" variability="continuous">
      <Real unit="m/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="16" description="True roll angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="17" description="True pitch angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="18" description="True yaw angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="phi_dot" valueReference="19" description="True roll-angle rate dphi/dt (Euler-angle rate)" causality="output" variability="continuous">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="theta_dot" valueReference="20" description="True pitch-angle rate dtheta/dt (Euler-angle rate)" causality="output" variability="continuous">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="21" description="True yaw-angle rate dpsi/dt (Euler-angle rate)" causality="output" variability="continuous">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="meas_x" valueReference="22" description="Measured x: true x + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="meas_y" valueReference="23" description="Measured y: true y + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="meas_z" valueReference="24" description="Measured z: true z + N(0, noise_std_pos) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="meas_phi" valueReference="25" description="Measured roll: true phi + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="meas_theta" valueReference="26" description="Measured pitch: true theta + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="meas_psi" valueReference="27" description="Measured yaw: true psi + N(0, noise_std_att) (seeded by noise_seed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="d_x" valueReference="28" description="Total x disturbance now acting: dist_gain_x sin(0.1 t) + d_ext_x" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_y" valueReference="29" description="Total y disturbance now acting: dist_gain_y (1 for t &gt;= 50 s) + d_ext_y" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_z" valueReference="30" description="Total z disturbance now acting: dist_gain_z (0.1 + 0.01 t for t &lt; 100 s) + d_ext_z" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_phi" valueReference="31" description="Total roll disturbance now acting: dist_gain_phi N(0.75, var 0.1) held 15 s + d_ext_phi" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_theta" valueReference="32" description="Total pitch disturbance now acting: dist_gain_theta U[-0.5, 0.5] held 15 s + d_ext_theta" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_psi" valueReference="33" description="Total yaw disturbance now acting: dist_gain_psi band-limited white noise (power 0.05, Ts 1 s) + d_ext_psi" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="U_p" valueReference="34" description="Total thrust U_p = b (w1^2 + w2^2 + w3^2 + w4^2)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_phi" valueReference="35" description="Roll input U_phi = b (w4^2 - w2^2) (roll torque l U_phi)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_theta" valueReference="36" description="Pitch input U_theta = b (w3^2 - w1^2) (pitch torque l U_theta)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_psi" valueReference="37" description="Yaw torque U_psi = d (w1^2 - w2^2 + w3^2 - w4^2)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="Omega_r" valueReference="38" description="Residual rotor speed Omega_r = w1 - w2 + w3 - w4 (gyroscopic term)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="f1" valueReference="39" description="Rotor 1 thrust b w1^2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f2" valueReference="40" description="Rotor 2 thrust b w2^2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f3" valueReference="41" description="Rotor 3 thrust b w3^2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f4" valueReference="42" description="Rotor 4 thrust b w4^2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="tau1" valueReference="43" description="Rotor 1 reaction torque d w1^2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau2" valueReference="44" description="Rotor 2 reaction torque d w2^2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau3" valueReference="45" description="Rotor 3 reaction torque d w3^2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau4" valueReference="46" description="Rotor 4 reaction torque d w4^2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="47" description="Mass m (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.65" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_length" valueReference="48" description="Arm length l, centre of mass to rotor (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.235" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_coeff" valueReference="49" description="Thrust coefficient b (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="N.s2" start="2.98e-6" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_coeff" valueReference="50" description="Drag (reaction torque) coefficient d (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" start="7.5e-7" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_inertia" valueReference="51" description="Rotor inertia Jr (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="3.357e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ix" valueReference="52" description="Airframe inertia about x, roll (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0075" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Iy" valueReference="53" description="Airframe inertia about y, pitch (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0075" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="54" description="Airframe inertia about z, yaw (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0013" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ax" valueReference="55" description="Linear drag coefficient along x (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ay" valueReference="56" description="Linear drag coefficient along y (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Az" valueReference="57" description="Linear drag coefficient along z (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="58" description="Gravitational acceleration, acting in -z (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="59" description="Initial x" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="60" description="Initial y" causality="parameter" variability="fixed">
      <Real unit="m" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="61" description="Initial z (0: on the ground; must be &gt;= 0 with ground_contact)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi0" valueReference="62" description="Initial roll angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta0" valueReference="63" description="Initial pitch angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi0" valueReference="64" description="Initial yaw angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vx0" valueReference="65" description="Initial velocity dx/dt" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vy0" valueReference="66" description="Initial velocity dy/dt" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vz0" valueReference="67" description="Initial velocity dz/dt" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi_dot0" valueReference="68" description="Initial roll-angle rate" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_dot0" valueReference="69" description="Initial pitch-angle rate" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot0" valueReference="70" description="Initial yaw-angle rate" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbances" valueReference="71" description="Built-in disturbance profiles on (true) or off (false); the d_ext_* inputs act either way" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_x" valueReference="72" description="Scale of the built-in x profile sin(0.1 t)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_y" valueReference="73" description="Scale of the built-in y profile (step of 1 at t = 50 s)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_z" valueReference="74" description="Scale of the built-in z profile (ramp 0.1 + 0.01 t until t = 100 s)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_phi" valueReference="75" description="Scale of the built-in roll profile (Gaussian, mean 0.75, variance 0.1, held 15 s)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_theta" valueReference="76" description="Scale of the built-in pitch profile (uniform on [-0.5, 0.5], held 15 s)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="dist_gain_psi" valueReference="77" description="Scale of the built-in yaw profile (band-limited white noise, power 0.05, Ts 1 s)" causality="parameter" variability="tunable">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance_seed" valueReference="78" description="Seed of the random disturbance profiles (one ChaCha8 stream per channel)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="noise_std_pos" valueReference="79" description="Standard deviation of the position measurement noise" causality="parameter" variability="fixed">
      <Real unit="m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_std_att" valueReference="80" description="Standard deviation of the attitude measurement noise" causality="parameter" variability="fixed">
      <Real unit="rad" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="81" description="Seed of the measurement noise (one ChaCha8 stream)" causality="parameter" variability="fixed">
      <Integer start="2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_max" valueReference="82" description="Largest rotor speed the plant applies (inputs are clamped to [0, omega_max]; &gt; 0)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1500" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_contact" valueReference="83" description="Ground at z = 0: the vehicle rests on it and lands inelastically" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="max_internal_step" valueReference="84" description="Largest internal RK4 step (&gt; 0); steps also end at every disturbance jump" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="on_ground" valueReference="85" description="True while the vehicle is in contact with the ground (ground_contact on, z &lt;= 0, vz &lt;= 0)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="max_pitch" valueReference="86" description="Validity limit on |theta| (&gt; 0): a step that reaches it is discarded (fmi2Discard); pi/2 is the gimbal lock of the Euler angles of eq. 1, a larger value lets the equations run past it" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega1_applied" valueReference="87" description="Rotor 1 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega2_applied" valueReference="88" description="Rotor 2 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega3_applied" valueReference="89" description="Rotor 3 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega4_applied" valueReference="90" description="Rotor 4 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau &gt; 0)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_tau" valueReference="91" description="Rotor time constant tau (&gt;= 0): tau w&apos; = clamp(omega_cmd) - w; 0 applies the clamped command at once; rotors start at the clamped command of initialization" causality="parameter" variability="fixed">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_delay_samples" valueReference="92" description="Sensor delay in communication points (0..1000): meas_* at point k is the measurement taken at point k - N; the first measurement is repeated until N points exist" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="wind_x" valueReference="93" description="Wind velocity, x (inertial frame): the linear drag acts on vx - wind_x (0: still air, the paper&apos;s model)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_y" valueReference="94" description="Wind velocity, y (inertial frame): the linear drag acts on vy - wind_y" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_z" valueReference="95" description="Wind velocity, z (inertial frame, up): the linear drag acts on vz - wind_z" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega1_rotor" valueReference="96" description="Rotor 1 speed state w1 of the lag tau w&apos; = clamp(omega1) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="omega2_rotor" valueReference="97" description="Rotor 2 speed state w2 of the lag tau w&apos; = clamp(omega2) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="omega3_rotor" valueReference="98" description="Rotor 3 speed state w3 of the lag tau w&apos; = clamp(omega3) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="omega4_rotor" valueReference="99" description="Rotor 4 speed state w4 of the lag tau w&apos; = clamp(omega4) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" reinit="true"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi)" valueReference="100" description="Roll-angle rate dphi/dt = phi_dot (eq. 1: x1&apos; = x2); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="17"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi_dot)" valueReference="101" description="Roll angular acceleration (eq. 1: phi_ddot = theta_dot psi_dot (Iy - Iz)/Ix + theta_dot Omega_r Jr/Ix + (l/Ix) U_phi + d_phi); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="20"/>
    </ScalarVariable>
    <ScalarVariable name="der(theta)" valueReference="102" description="Pitch-angle rate dtheta/dt = theta_dot (eq. 1: x3&apos; = x4); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="18"/>
    </ScalarVariable>
    <ScalarVariable name="der(theta_dot)" valueReference="103" description="Pitch angular acceleration (eq. 1: theta_ddot = phi_dot psi_dot (Iz - Ix)/Iy - phi_dot Omega_r Jr/Iy + (l/Iy) U_theta + d_theta); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="21"/>
    </ScalarVariable>
    <ScalarVariable name="der(psi)" valueReference="104" description="Yaw-angle rate dpsi/dt = psi_dot (eq. 1: x5&apos; = x6); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="19"/>
    </ScalarVariable>
    <ScalarVariable name="der(psi_dot)" valueReference="105" description="Yaw angular acceleration (eq. 1: psi_ddot = phi_dot theta_dot (Ix - Iy)/Iz + U_psi/Iz + d_psi); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="22"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="106" description="Velocity dx/dt = vx (eq. 1: x7&apos; = x8); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="11"/>
    </ScalarVariable>
    <ScalarVariable name="der(vx)" valueReference="107" description="Acceleration x (eq. 1: x_ddot = (cos phi sin theta cos psi + sin phi sin psi) U_p/m - (Ax/m) (vx - wind_x) + d_x); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="14"/>
    </ScalarVariable>
    <ScalarVariable name="der(y)" valueReference="108" description="Velocity dy/dt = vy (eq. 1: x9&apos; = x10); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="12"/>
    </ScalarVariable>
    <ScalarVariable name="der(vy)" valueReference="109" description="Acceleration y (eq. 1: y_ddot = (cos phi sin theta sin psi - sin phi cos psi) U_p/m - (Ay/m) (vy - wind_y) + d_y); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="15"/>
    </ScalarVariable>
    <ScalarVariable name="der(z)" valueReference="110" description="Velocity dz/dt = vz (eq. 1: x11&apos; = x12); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="13"/>
    </ScalarVariable>
    <ScalarVariable name="der(vz)" valueReference="111" description="Acceleration z (eq. 1: z_ddot = (cos phi cos theta) U_p/m - g - (Az/m) (vz - wind_z) + d_z); 0 while resting on the ground" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="16"/>
    </ScalarVariable>
    <ScalarVariable name="der(omega1_rotor)" valueReference="112" description="Rotor 1 acceleration (docs/model.md, Rotor dynamics: tau w1&apos; = clamp(omega1) - w1; 0 when motor_tau = 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="97"/>
    </ScalarVariable>
    <ScalarVariable name="der(omega2_rotor)" valueReference="113" description="Rotor 2 acceleration (docs/model.md, Rotor dynamics: tau w2&apos; = clamp(omega2) - w2; 0 when motor_tau = 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="98"/>
    </ScalarVariable>
    <ScalarVariable name="der(omega3_rotor)" valueReference="114" description="Rotor 3 acceleration (docs/model.md, Rotor dynamics: tau w3&apos; = clamp(omega3) - w3; 0 when motor_tau = 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="99"/>
    </ScalarVariable>
    <ScalarVariable name="der(omega4_rotor)" valueReference="115" description="Rotor 4 acceleration (docs/model.md, Rotor dynamics: tau w4&apos; = clamp(omega4) - w4; 0 when motor_tau = 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="100"/>
    </ScalarVariable>
    <ScalarVariable name="event_ground" valueReference="116" description="Ground contact: in flight z (touchdown when it reaches 0); on the ground the free vertical acceleration at rest, air-relative (lift-off when it becomes positive)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="event_pitch_up" valueReference="117" description="Pitch validity: max_pitch - theta (the simulation terminates when it reaches 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="event_pitch_down" valueReference="118" description="Pitch validity: max_pitch + theta (the simulation terminates when it reaches 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_period" valueReference="119" description="Model Exchange only: the sensor&apos;s sample period (&gt; 0): with noise or a delay, meas_* are sampled at t0 + k sensor_period and held between samples (sensor_delay_samples counts samples); an ideal sensor is continuous. Co-Simulation samples at every communication point and ignores it" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies="11" dependenciesKind="dependent"/>
      <Unknown index="24" dependencies="12" dependenciesKind="dependent"/>
      <Unknown index="25" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="26" dependencies="17" dependenciesKind="dependent"/>
      <Unknown index="27" dependencies="18" dependenciesKind="dependent"/>
      <Unknown index="28" dependencies="19" dependenciesKind="dependent"/>
      <Unknown index="29" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="30" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="31" dependencies="7" dependenciesKind="dependent"/>
      <Unknown index="32" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="33" dependencies="9" dependenciesKind="dependent"/>
      <Unknown index="34" dependencies="10" dependenciesKind="dependent"/>
      <Unknown index="35" dependencies="1 2 3 4 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="2 4 98 100" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="1 3 97 99" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="1 2 3 4 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="1 2 3 4 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="1 97" dependenciesKind="dependent dependent"/>
      <Unknown index="41" dependencies="2 98" dependenciesKind="dependent dependent"/>
      <Unknown index="42" dependencies="3 99" dependenciesKind="dependent dependent"/>
      <Unknown index="43" dependencies="4 100" dependenciesKind="dependent dependent"/>
      <Unknown index="44" dependencies="1 97" dependenciesKind="dependent dependent"/>
      <Unknown index="45" dependencies="2 98" dependenciesKind="dependent dependent"/>
      <Unknown index="46" dependencies="3 99" dependenciesKind="dependent dependent"/>
      <Unknown index="47" dependencies="4 100" dependenciesKind="dependent dependent"/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="88" dependencies="1 97" dependenciesKind="dependent dependent"/>
      <Unknown index="89" dependencies="2 98" dependenciesKind="dependent dependent"/>
      <Unknown index="90" dependencies="3 99" dependenciesKind="dependent dependent"/>
      <Unknown index="91" dependencies="4 100" dependenciesKind="dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="101" dependencies="20" dependenciesKind="dependent"/>
      <Unknown index="102" dependencies="1 2 3 4 8 21 22 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="103" dependencies="21" dependenciesKind="dependent"/>
      <Unknown index="104" dependencies="1 2 3 4 9 20 22 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="22" dependenciesKind="dependent"/>
      <Unknown index="106" dependencies="1 2 3 4 10 20 21 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="107" dependencies="14" dependenciesKind="dependent"/>
      <Unknown index="108" dependencies="1 2 3 4 5 14 17 18 19 94 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="15" dependenciesKind="dependent"/>
      <Unknown index="110" dependencies="1 2 3 4 6 15 17 18 19 95 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="16" dependenciesKind="dependent"/>
      <Unknown index="112" dependencies="1 2 3 4 7 16 17 18 96 97 98 99 100" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="113" dependencies="1 97" dependenciesKind="dependent dependent"/>
      <Unknown index="114" dependencies="2 98" dependenciesKind="dependent dependent"/>
      <Unknown index="115" dependencies="3 99" dependenciesKind="dependent dependent"/>
      <Unknown index="116" dependencies="4 100" dependenciesKind="dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="86"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
