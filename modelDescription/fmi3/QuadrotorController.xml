<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadrotorController" instantiationToken="{828eee8e-effb-670b-0da4-e2d6a2ae7edd}" description="Command-filtered backstepping quadrotor controller with a disturbance observer and a high-gain observer (Mustafa 2025), sampled-data, with a cascaded PID baseline" author="fmu-controller" version="0.1.0" generationTool="fmi-cs (quadrotor FMUs, Rust)" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="QuadrotorController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="sqrt(rad)/s"/>
    <Unit name="sqrt(m)/s"/>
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
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
    </Unit>
    <Unit name="s/sqrt(m)"/>
    <Unit name="s/sqrt(rad)"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="1" unit="1"/>
    <Float64Type name="sqrt(rad)/s" unit="sqrt(rad)/s"/>
    <Float64Type name="sqrt(m)/s" unit="sqrt(m)/s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="N.s2" unit="N.s2"/>
    <Float64Type name="N.m.s2" unit="N.m.s2"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="kg/s" unit="kg/s"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="1/s3" unit="1/s3"/>
    <Float64Type name="s/sqrt(m)" unit="s/sqrt(m)"/>
    <Float64Type name="s/sqrt(rad)" unit="s/sqrt(rad)"/>
    <EnumerationType name="ControlLaw" description="Which control law runs">
      <Item name="backstepping" value="1" description="Command-filtered backstepping with DO and HGO (the paper)"/>
      <Item name="pid" value="2" description="Cascaded PID baseline"/>
    </EnumerationType>
    <EnumerationType name="Reference" description="Which reference the controller follows">
      <Item name="paper_helix" value="1" description="x = 3 - 3 cos(t/15), y = 2 + 3 sin(t/15), z = 1 + t/10, psi = psi_helix"/>
      <Item name="external" value="2" description="The inputs x_ref, y_ref, z_ref, psi_ref"/>
      <Item name="hover" value="3" description="Hold (hover_x, hover_y, hover_z, psi_helix)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages with status Warning (fmi2Warning, fmi3Warning)"/>
    <Category name="logStatusDiscard" description="Messages with status Discard (fmi2Discard, fmi3Discard)"/>
    <Category name="logStatusError" description="Messages with status Error (fmi2Error, fmi3Error)"/>
    <Category name="logFmiCalls" description="Every FMI function call with its arguments"/>
    <Category name="logAll" description="All messages of every category"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="174" description="Simulation time (the end of the last completed step)" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="meas_x" valueReference="0" description="Measured position x (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="meas_y" valueReference="1" description="Measured position y (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="meas_z" valueReference="2" description="Measured position z (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="meas_phi" valueReference="3" description="Measured roll angle phi (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="rad" start="0"/>
    <Float64 name="meas_theta" valueReference="4" description="Measured pitch angle theta (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="rad" start="0"/>
    <Float64 name="meas_psi" valueReference="5" description="Measured yaw angle psi (sample at the end of the coming step)" causality="input" variability="continuous" declaredType="rad" start="0"/>
    <Float64 name="vx" valueReference="6" description="Velocity vx, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="vy" valueReference="7" description="Velocity vy, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="vz" valueReference="8" description="Velocity vz, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="m/s" start="0"/>
    <Float64 name="phi_dot" valueReference="9" description="Euler-angle rate phi_dot, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="rad/s" start="0"/>
    <Float64 name="theta_dot" valueReference="10" description="Euler-angle rate theta_dot, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="rad/s" start="0"/>
    <Float64 name="psi_dot" valueReference="11" description="Euler-angle rate psi_dot, read only when use_state_observer = false" causality="input" variability="continuous" declaredType="rad/s" start="0"/>
    <Float64 name="x_ref" valueReference="12" description="External reference x, read only when reference = external" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="y_ref" valueReference="13" description="External reference y, read only when reference = external" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="z_ref" valueReference="14" description="External reference z, read only when reference = external" causality="input" variability="continuous" declaredType="m" start="0"/>
    <Float64 name="psi_ref" valueReference="15" description="External yaw reference, read only when reference = external" causality="input" variability="continuous" declaredType="rad" start="0"/>
    <Float64 name="omega1" valueReference="16" description="Rotor speed command of rotor 1, clamped to [omega_min, omega_max]" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega2" valueReference="17" description="Rotor speed command of rotor 2, clamped to [omega_min, omega_max]" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega3" valueReference="18" description="Rotor speed command of rotor 3, clamped to [omega_min, omega_max]" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="omega4" valueReference="19" description="Rotor speed command of rotor 4, clamped to [omega_min, omega_max]" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="U_p" valueReference="20" description="Total thrust of the commanded rotor speeds" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_phi" valueReference="21" description="Roll input of the commanded rotor speeds (roll torque = arm_length U_phi)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_theta" valueReference="22" description="Pitch input of the commanded rotor speeds (pitch torque = arm_length U_theta)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U_psi" valueReference="23" description="Yaw torque of the commanded rotor speeds" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="U_x" valueReference="24" description="Virtual acceleration U_x of the position law, after the tilt and thrust limits" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="U_y" valueReference="25" description="Virtual acceleration U_y of the position law, after the tilt and thrust limits" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="U_z" valueReference="26" description="Virtual acceleration U_z of the position law, after the tilt and thrust limits" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="phi_des" valueReference="27" description="Desired roll from the coupling (reference of the roll command filter)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="theta_des" valueReference="28" description="Desired pitch from the coupling (reference of the pitch command filter)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="psi_des" valueReference="29" description="Desired yaw (the yaw reference)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="ref_x" valueReference="30" description="Raw reference x in use at the output&apos;s time" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="ref_y" valueReference="31" description="Raw reference y in use at the output&apos;s time" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="ref_z" valueReference="32" description="Raw reference z in use at the output&apos;s time" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="x_hat" valueReference="33" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): x" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="vx_hat" valueReference="34" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vx" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="y_hat" valueReference="35" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): y" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="vy_hat" valueReference="36" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vy" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="z_hat" valueReference="37" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): z" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="vz_hat" valueReference="38" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vz" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="phi_hat" valueReference="39" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="phi_dot_hat" valueReference="40" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi_dot" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="theta_hat" valueReference="41" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="theta_dot_hat" valueReference="42" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta_dot" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="psi_hat" valueReference="43" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="psi_dot_hat" valueReference="44" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi_dot" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="d_hat_phi" valueReference="45" description="Disturbance-observer estimate of the roll disturbance d_phi" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="d_hat_theta" valueReference="46" description="Disturbance-observer estimate of the pitch disturbance d_theta" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="d_hat_psi" valueReference="47" description="Disturbance-observer estimate of the yaw disturbance d_psi" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="d_hat_x" valueReference="48" description="Disturbance-observer estimate of the x disturbance d_x" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="d_hat_y" valueReference="49" description="Disturbance-observer estimate of the y disturbance d_y" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="d_hat_z" valueReference="50" description="Disturbance-observer estimate of the z disturbance d_z" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="z1_phi" valueReference="51" description="Command filter output z1 (filtered reference) of the roll channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="z1_theta" valueReference="52" description="Command filter output z1 (filtered reference) of the pitch channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="z1_psi" valueReference="53" description="Command filter output z1 (filtered reference) of the yaw channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="z1_x" valueReference="54" description="Command filter output z1 (filtered reference) of the x channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="z1_y" valueReference="55" description="Command filter output z1 (filtered reference) of the y channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="z1_z" valueReference="56" description="Command filter output z1 (filtered reference) of the z channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="z2_phi" valueReference="57" description="Command filter output z2 (filtered reference rate) of the roll channel" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="z2_theta" valueReference="58" description="Command filter output z2 (filtered reference rate) of the pitch channel" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="z2_psi" valueReference="59" description="Command filter output z2 (filtered reference rate) of the yaw channel" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="z2_x" valueReference="60" description="Command filter output z2 (filtered reference rate) of the x channel" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="z2_y" valueReference="61" description="Command filter output z2 (filtered reference rate) of the y channel" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="z2_z" valueReference="62" description="Command filter output z2 (filtered reference rate) of the z channel" causality="output" variability="continuous" declaredType="m/s"/>
    <Boolean name="rotor_saturated" valueReference="63" description="true when the last rotor command was clamped to [omega_min, omega_max]" causality="output" variability="discrete"/>
    <Boolean name="use_disturbance_observer" valueReference="64" description="Feed the disturbance estimates d_hat into the control law (false: d_hat = 0 in the law; the observer still runs)" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="use_state_observer" valueReference="65" description="Use the high-gain observer (false: state feedback from the measured positions and angles and the rate inputs)" causality="parameter" variability="fixed" start="true"/>
    <Enumeration name="control_law" valueReference="66" description="Control law: backstepping (the paper) or the cascaded PID baseline" causality="parameter" variability="fixed" declaredType="ControlLaw" start="1"/>
    <Enumeration name="reference" valueReference="67" description="Reference: the paper&apos;s helix, the external inputs x_ref y_ref z_ref psi_ref, or hover" causality="parameter" variability="fixed" declaredType="Reference" start="1"/>
    <Boolean name="model_drag" valueReference="68" description="Model the linear drag -A/m v in the position observers and position laws" causality="parameter" variability="fixed" start="true"/>
    <Boolean name="hgo_uses_d_hat" valueReference="69" description="Add d_hat to the high-gain observer&apos;s model (a documented option; the paper leaves it out)" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="psi_helix" valueReference="70" description="Yaw reference on the helix and in hover" causality="parameter" variability="fixed" declaredType="rad" start="0"/>
    <Float64 name="hover_x" valueReference="71" description="Hover position x (reference = hover)" causality="parameter" variability="fixed" declaredType="m" start="0"/>
    <Float64 name="hover_y" valueReference="72" description="Hover position y (reference = hover)" causality="parameter" variability="fixed" declaredType="m" start="2"/>
    <Float64 name="hover_z" valueReference="73" description="Hover position z (reference = hover)" causality="parameter" variability="fixed" declaredType="m" start="1"/>
    <Float64 name="p_phi" valueReference="74" description="Virtual-control gain p (nu = -p xi1 + z2), roll channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="20"/>
    <Float64 name="p_theta" valueReference="75" description="Virtual-control gain p (nu = -p xi1 + z2), pitch channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="20"/>
    <Float64 name="p_psi" valueReference="76" description="Virtual-control gain p (nu = -p xi1 + z2), yaw channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="20"/>
    <Float64 name="p_x" valueReference="77" description="Virtual-control gain p (nu = -p xi1 + z2), x channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="p_y" valueReference="78" description="Virtual-control gain p (nu = -p xi1 + z2), y channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="p_z" valueReference="79" description="Virtual-control gain p (nu = -p xi1 + z2), z channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="k_phi" valueReference="80" description="Control gain k of the second error xi2, roll channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="5"/>
    <Float64 name="k_theta" valueReference="81" description="Control gain k of the second error xi2, pitch channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="5"/>
    <Float64 name="k_psi" valueReference="82" description="Control gain k of the second error xi2, yaw channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="5"/>
    <Float64 name="k_x" valueReference="83" description="Control gain k of the second error xi2, x channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="k_y" valueReference="84" description="Control gain k of the second error xi2, y channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="k_z" valueReference="85" description="Control gain k of the second error xi2, z channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="beta1_phi" valueReference="86" description="High-gain observer gain beta1, roll channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta1_theta" valueReference="87" description="High-gain observer gain beta1, pitch channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta1_psi" valueReference="88" description="High-gain observer gain beta1, yaw channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta1_x" valueReference="89" description="High-gain observer gain beta1, x channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta1_y" valueReference="90" description="High-gain observer gain beta1, y channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta1_z" valueReference="91" description="High-gain observer gain beta1, z channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="1"/>
    <Float64 name="beta2_phi" valueReference="92" description="High-gain observer gain beta2, roll channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="beta2_theta" valueReference="93" description="High-gain observer gain beta2, pitch channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="beta2_psi" valueReference="94" description="High-gain observer gain beta2, yaw channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="beta2_x" valueReference="95" description="High-gain observer gain beta2, x channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="beta2_y" valueReference="96" description="High-gain observer gain beta2, y channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="beta2_z" valueReference="97" description="High-gain observer gain beta2, z channel" causality="parameter" variability="fixed" declaredType="1" min="0" start="2"/>
    <Float64 name="eps_phi" valueReference="98" description="High-gain observer parameter eps (&gt; 0), roll channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="eps_theta" valueReference="99" description="High-gain observer parameter eps (&gt; 0), pitch channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="eps_psi" valueReference="100" description="High-gain observer parameter eps (&gt; 0), yaw channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="eps_x" valueReference="101" description="High-gain observer parameter eps (&gt; 0), x channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="eps_y" valueReference="102" description="High-gain observer parameter eps (&gt; 0), y channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="eps_z" valueReference="103" description="High-gain observer parameter eps (&gt; 0), z channel" causality="parameter" variability="fixed" declaredType="s" min="0" start="1e-5"/>
    <Float64 name="m1_phi" valueReference="104" description="Command-filter (Levant) gain m1, roll channel" causality="parameter" variability="fixed" declaredType="sqrt(rad)/s" min="0" start="5"/>
    <Float64 name="m1_theta" valueReference="105" description="Command-filter (Levant) gain m1, pitch channel" causality="parameter" variability="fixed" declaredType="sqrt(rad)/s" min="0" start="5"/>
    <Float64 name="m1_psi" valueReference="106" description="Command-filter (Levant) gain m1, yaw channel" causality="parameter" variability="fixed" declaredType="sqrt(rad)/s" min="0" start="5"/>
    <Float64 name="m1_x" valueReference="107" description="Command-filter (Levant) gain m1, x channel" causality="parameter" variability="fixed" declaredType="sqrt(m)/s" min="0" start="1.5"/>
    <Float64 name="m1_y" valueReference="108" description="Command-filter (Levant) gain m1, y channel" causality="parameter" variability="fixed" declaredType="sqrt(m)/s" min="0" start="1.5"/>
    <Float64 name="m1_z" valueReference="109" description="Command-filter (Levant) gain m1, z channel" causality="parameter" variability="fixed" declaredType="sqrt(m)/s" min="0" start="1.5"/>
    <Float64 name="m2_phi" valueReference="110" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), roll channel" causality="parameter" variability="fixed" declaredType="rad/s2" min="0" start="10"/>
    <Float64 name="m2_theta" valueReference="111" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), pitch channel" causality="parameter" variability="fixed" declaredType="rad/s2" min="0" start="10"/>
    <Float64 name="m2_psi" valueReference="112" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), yaw channel" causality="parameter" variability="fixed" declaredType="rad/s2" min="0" start="10"/>
    <Float64 name="m2_x" valueReference="113" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), x channel" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="1"/>
    <Float64 name="m2_y" valueReference="114" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), y channel" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="1"/>
    <Float64 name="m2_z" valueReference="115" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), z channel" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="1"/>
    <Float64 name="lambda_phi" valueReference="116" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), roll channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="10"/>
    <Float64 name="lambda_theta" valueReference="117" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), pitch channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="10"/>
    <Float64 name="lambda_psi" valueReference="118" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), yaw channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="10"/>
    <Float64 name="lambda_x" valueReference="119" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), x channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="lambda_y" valueReference="120" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), y channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="lambda_z" valueReference="121" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), z channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="2"/>
    <Float64 name="tau" valueReference="122" description="Time constant of the dynamic-surface filters (&gt; 0)" causality="parameter" variability="fixed" declaredType="s" min="0" start="0.1"/>
    <Float64 name="mass" valueReference="123" description="Nominal mass (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg" min="0" start="0.65"/>
    <Float64 name="arm_length" valueReference="124" description="Nominal arm length l (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="m" min="0" start="0.235"/>
    <Float64 name="thrust_coeff" valueReference="125" description="Nominal thrust coefficient b (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="N.s2" min="0" start="2.98e-6"/>
    <Float64 name="torque_coeff" valueReference="126" description="Nominal rotor torque coefficient d (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="N.m.s2" min="0" start="7.5e-7"/>
    <Float64 name="rotor_inertia" valueReference="127" description="Nominal rotor inertia Jr (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="3.357e-5"/>
    <Float64 name="Ix" valueReference="128" description="Nominal roll inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0075"/>
    <Float64 name="Iy" valueReference="129" description="Nominal pitch inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0075"/>
    <Float64 name="Iz" valueReference="130" description="Nominal yaw inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0" start="0.0013"/>
    <Float64 name="Ax" valueReference="131" description="Nominal linear drag coefficient x (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="Ay" valueReference="132" description="Nominal linear drag coefficient y (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="Az" valueReference="133" description="Nominal linear drag coefficient z (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="kg/s" min="0" start="0.25"/>
    <Float64 name="g" valueReference="134" description="Gravity (controller&apos;s model, Table 1)" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="omega_min" valueReference="135" description="Lowest rotor speed commanded" causality="parameter" variability="fixed" declaredType="rad/s" min="0" start="0"/>
    <Float64 name="omega_max" valueReference="136" description="Highest rotor speed commanded" causality="parameter" variability="fixed" declaredType="rad/s" min="0" start="1500"/>
    <Float64 name="tilt_max" valueReference="137" description="Tilt limit of the coupling (angle between thrust and vertical)" causality="parameter" variability="fixed" declaredType="rad" min="0" max="1.5707963267948966" start="0.5"/>
    <Float64 name="accel_z_min" valueReference="138" description="Lower limit of U_z + g in the coupling (&gt; 0)" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="2"/>
    <Float64 name="accel_z_max" valueReference="139" description="Upper limit of U_z + g in the coupling" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="19.62"/>
    <Float64 name="max_internal_step" valueReference="140" description="Longest internal step of the observers and filters within a communication step" causality="parameter" variability="fixed" declaredType="s" min="0" start="0.001"/>
    <Float64 name="pid_kp_phi" valueReference="141" description="PID baseline, proportional gain, roll channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="400"/>
    <Float64 name="pid_kp_theta" valueReference="142" description="PID baseline, proportional gain, pitch channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="400"/>
    <Float64 name="pid_kp_psi" valueReference="143" description="PID baseline, proportional gain, yaw channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="100"/>
    <Float64 name="pid_kp_x" valueReference="144" description="PID baseline, proportional gain, x channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="4"/>
    <Float64 name="pid_kp_y" valueReference="145" description="PID baseline, proportional gain, y channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="4"/>
    <Float64 name="pid_kp_z" valueReference="146" description="PID baseline, proportional gain, z channel" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="4"/>
    <Float64 name="pid_ki_phi" valueReference="147" description="PID baseline, integral gain, roll channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="400"/>
    <Float64 name="pid_ki_theta" valueReference="148" description="PID baseline, integral gain, pitch channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="400"/>
    <Float64 name="pid_ki_psi" valueReference="149" description="PID baseline, integral gain, yaw channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="50"/>
    <Float64 name="pid_ki_x" valueReference="150" description="PID baseline, integral gain, x channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="1"/>
    <Float64 name="pid_ki_y" valueReference="151" description="PID baseline, integral gain, y channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="1"/>
    <Float64 name="pid_ki_z" valueReference="152" description="PID baseline, integral gain, z channel" causality="parameter" variability="fixed" declaredType="1/s3" min="0" start="2"/>
    <Float64 name="pid_kd_phi" valueReference="153" description="PID baseline, derivative gain, roll channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="40"/>
    <Float64 name="pid_kd_theta" valueReference="154" description="PID baseline, derivative gain, pitch channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="40"/>
    <Float64 name="pid_kd_psi" valueReference="155" description="PID baseline, derivative gain, yaw channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="20"/>
    <Float64 name="pid_kd_x" valueReference="156" description="PID baseline, derivative gain, x channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="3"/>
    <Float64 name="pid_kd_y" valueReference="157" description="PID baseline, derivative gain, y channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="3"/>
    <Float64 name="pid_kd_z" valueReference="158" description="PID baseline, derivative gain, z channel" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="3"/>
    <Float64 name="eps_hat_phi" valueReference="159" description="High-gain observer eps in use (adaptive: max(eps_phi, c sqrt(sigma_hat_phi))), roll channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="eps_hat_theta" valueReference="160" description="High-gain observer eps in use (adaptive: max(eps_theta, c sqrt(sigma_hat_theta))), pitch channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="eps_hat_psi" valueReference="161" description="High-gain observer eps in use (adaptive: max(eps_psi, c sqrt(sigma_hat_psi))), yaw channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="eps_hat_x" valueReference="162" description="High-gain observer eps in use (adaptive: max(eps_x, c sqrt(sigma_hat_x))), x channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="eps_hat_y" valueReference="163" description="High-gain observer eps in use (adaptive: max(eps_y, c sqrt(sigma_hat_y))), y channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="eps_hat_z" valueReference="164" description="High-gain observer eps in use (adaptive: max(eps_z, c sqrt(sigma_hat_z))), z channel" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="sigma_hat_phi" valueReference="165" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), roll channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="sigma_hat_theta" valueReference="166" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), pitch channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="sigma_hat_psi" valueReference="167" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), yaw channel" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="sigma_hat_x" valueReference="168" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), x channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="sigma_hat_y" valueReference="169" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), y channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="sigma_hat_z" valueReference="170" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), z channel" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="hgo_c_pos" valueReference="171" description="Adaptive HGO gain of the position channels: eps = max(eps_*, hgo_c_pos sqrt(sigma_hat)); 0: fixed eps_* (the paper)" causality="parameter" variability="fixed" declaredType="s/sqrt(m)" min="0" start="0.35"/>
    <Float64 name="hgo_c_att" valueReference="172" description="Adaptive HGO gain of the attitude channels: eps = max(eps_*, hgo_c_att sqrt(sigma_hat)); 0: fixed eps_* (the paper)" causality="parameter" variability="fixed" declaredType="s/sqrt(rad)" min="0" start="0.3"/>
    <Float64 name="hgo_noise_tau" valueReference="173" description="Time constant of the noise-variance filter of the adaptive HGO (&gt; 0)" causality="parameter" variability="fixed" declaredType="s" min="0" start="2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <Output valueReference="159" dependencies=""/>
    <Output valueReference="160" dependencies=""/>
    <Output valueReference="161" dependencies=""/>
    <Output valueReference="162" dependencies=""/>
    <Output valueReference="163" dependencies=""/>
    <Output valueReference="164" dependencies=""/>
    <Output valueReference="165" dependencies=""/>
    <Output valueReference="166" dependencies=""/>
    <Output valueReference="167" dependencies=""/>
    <Output valueReference="168" dependencies=""/>
    <Output valueReference="169" dependencies=""/>
    <Output valueReference="170" dependencies=""/>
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
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="159"/>
    <InitialUnknown valueReference="160"/>
    <InitialUnknown valueReference="161"/>
    <InitialUnknown valueReference="162"/>
    <InitialUnknown valueReference="163"/>
    <InitialUnknown valueReference="164"/>
    <InitialUnknown valueReference="165"/>
    <InitialUnknown valueReference="166"/>
    <InitialUnknown valueReference="167"/>
    <InitialUnknown valueReference="168"/>
    <InitialUnknown valueReference="169"/>
    <InitialUnknown valueReference="170"/>
  </ModelStructure>
</fmiModelDescription>
