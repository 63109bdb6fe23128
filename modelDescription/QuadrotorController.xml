<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadrotorController" guid="{15df40d6-4901-8dcf-086e-4b017c14a698}" description="Command-filtered backstepping quadrotor controller with a disturbance observer and a high-gain observer (Mustafa 2025), sampled-data, with a cascaded PID baseline" author="fmu-controller" version="0.1.0" generationTool="fmi-cs (quadrotor FMUs, Rust)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuadrotorController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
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
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <SimpleType name="ControlLaw" description="Which control law runs">
      <Enumeration>
        <Item name="backstepping" value="1" description="Command-filtered backstepping with DO and HGO (the paper)"/>
        <Item name="pid" value="2" description="Cascaded PID baseline"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Reference" description="Which reference the controller follows">
      <Enumeration>
        <Item name="paper_helix" value="1" description="x = 3 - 3 cos(t/15), y = 2 + 3 sin(t/15), z = 1 + t/10, psi = psi_helix"/>
        <Item name="external" value="2" description="The inputs x_ref, y_ref, z_ref, psi_ref"/>
        <Item name="hover" value="3" description="Hold (hover_x, hover_y, hover_z, psi_helix)"/>
      </Enumeration>
    </SimpleType>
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
    <ScalarVariable name="meas_x" valueReference="0" description="Measured position x (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_y" valueReference="1" description="Measured position y (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_z" valueReference="2" description="Measured position z (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_phi" valueReference="3" description="Measured roll angle phi (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_theta" valueReference="4" description="Measured pitch angle theta (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_psi" valueReference="5" description="Measured yaw angle psi (sample at the end of the coming step)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vx" valueReference="6" description="Velocity vx, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vy" valueReference="7" description="Velocity vy, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vz" valueReference="8" description="Velocity vz, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="phi_dot" valueReference="9" description="Euler-angle rate phi_dot, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_dot" valueReference="10" description="Euler-angle rate theta_dot, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="11" description="Euler-angle rate psi_dot, read only when use_state_observer = false" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_ref" valueReference="12" description="External reference x, read only when reference = external" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_ref" valueReference="13" description="External reference y, read only when reference = external" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="z_ref" valueReference="14" description="External reference z, read only when reference = external" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ref" valueReference="15" description="External yaw reference, read only when reference = external" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega1" valueReference="16" description="Rotor speed command of rotor 1, clamped to [omega_min, omega_max]" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega2" valueReference="17" description="Rotor speed command of rotor 2, clamped to [omega_min, omega_max]" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega3" valueReference="18" description="Rotor speed command of rotor 3, clamped to [omega_min, omega_max]" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega4" valueReference="19" description="Rotor speed command of rotor 4, clamped to [omega_min, omega_max]" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="U_p" valueReference="20" description="Total thrust of the commanded rotor speeds" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_phi" valueReference="21" description="Roll input of the commanded rotor speeds (roll torque = arm_length U_phi)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_theta" valueReference="22" description="Pitch input of the commanded rotor speeds (pitch torque = arm_length U_theta)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U_psi" valueReference="23" description="Yaw torque of the commanded rotor speeds" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="U_x" valueReference="24" description="Virtual acceleration U_x of the position law, after the tilt and thrust limits" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="U_y" valueReference="25" description="Virtual acceleration U_y of the position law, after the tilt and thrust limits" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="U_z" valueReference="26" description="Virtual acceleration U_z of the position law, after the tilt and thrust limits" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="phi_des" valueReference="27" description="Desired roll from the coupling (reference of the roll command filter)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_des" valueReference="28" description="Desired pitch from the coupling (reference of the pitch command filter)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_des" valueReference="29" description="Desired yaw (the yaw reference)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="ref_x" valueReference="30" description="Raw reference x in use at the output&apos;s time" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ref_y" valueReference="31" description="Raw reference y in use at the output&apos;s time" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ref_z" valueReference="32" description="Raw reference z in use at the output&apos;s time" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x_hat" valueReference="33" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): x" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vx_hat" valueReference="34" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vx" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="y_hat" valueReference="35" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vy_hat" valueReference="36" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vy" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="z_hat" valueReference="37" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): z" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vz_hat" valueReference="38" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vz" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="phi_hat" valueReference="39" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="phi_dot_hat" valueReference="40" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi_dot" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat" valueReference="41" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_dot_hat" valueReference="42" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta_dot" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_hat" valueReference="43" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_hat" valueReference="44" description="State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi_dot" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_phi" valueReference="45" description="Disturbance-observer estimate of the roll disturbance d_phi" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_theta" valueReference="46" description="Disturbance-observer estimate of the pitch disturbance d_theta" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_psi" valueReference="47" description="Disturbance-observer estimate of the yaw disturbance d_psi" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_x" valueReference="48" description="Disturbance-observer estimate of the x disturbance d_x" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_y" valueReference="49" description="Disturbance-observer estimate of the y disturbance d_y" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_z" valueReference="50" description="Disturbance-observer estimate of the z disturbance d_z" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="z1_phi" valueReference="51" description="Command filter output z1 (filtered reference) of the roll channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="z1_theta" valueReference="52" description="Command filter output z1 (filtered reference) of the pitch channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="z1_psi" valueReference="53" description="Command filter output z1 (filtered reference) of the yaw channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="z1_x" valueReference="54" description="Command filter output z1 (filtered reference) of the x channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z1_y" valueReference="55" description="Command filter output z1 (filtered reference) of the y channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z1_z" valueReference="56" description="Command filter output z1 (filtered reference) of the z channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z2_phi" valueReference="57" description="Command filter output z2 (filtered reference rate) of the roll channel" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_theta" valueReference="58" description="Command filter output z2 (filtered reference rate) of the pitch channel" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_psi" valueReference="59" description="Command filter output z2 (filtered reference rate) of the yaw channel" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_x" valueReference="60" description="Command filter output z2 (filtered reference rate) of the x channel" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_y" valueReference="61" description="Command filter output z2 (filtered reference rate) of the y channel" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_z" valueReference="62" description="Command filter output z2 (filtered reference rate) of the z channel" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_saturated" valueReference="63" description="true when the last rotor command was clamped to [omega_min, omega_max]" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="use_disturbance_observer" valueReference="64" description="Feed the disturbance estimates d_hat into the control law (false: d_hat = 0 in the law; the observer still runs)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="use_state_observer" valueReference="65" description="Use the high-gain observer (false: state feedback from the measured positions and angles and the rate inputs)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="control_law" valueReference="66" description="Control law: backstepping (the paper) or the cascaded PID baseline" causality="parameter" variability="fixed">
      <Enumeration declaredType="ControlLaw" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="reference" valueReference="67" description="Reference: the paper&apos;s helix, the external inputs x_ref y_ref z_ref psi_ref, or hover" causality="parameter" variability="fixed">
      <Enumeration declaredType="Reference" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="model_drag" valueReference="68" description="Model the linear drag -A/m v in the position observers and position laws" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="hgo_uses_d_hat" valueReference="69" description="Add d_hat to the high-gain observer&apos;s model (a documented option; the paper leaves it out)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="psi_helix" valueReference="70" description="Yaw reference on the helix and in hover" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="hover_x" valueReference="71" description="Hover position x (reference = hover)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="hover_y" valueReference="72" description="Hover position y (reference = hover)" causality="parameter" variability="fixed">
      <Real unit="m" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="hover_z" valueReference="73" description="Hover position z (reference = hover)" causality="parameter" variability="fixed">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_phi" valueReference="74" description="Virtual-control gain p (nu = -p xi1 + z2), roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="20" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_theta" valueReference="75" description="Virtual-control gain p (nu = -p xi1 + z2), pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="20" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_psi" valueReference="76" description="Virtual-control gain p (nu = -p xi1 + z2), yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="20" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_x" valueReference="77" description="Virtual-control gain p (nu = -p xi1 + z2), x channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_y" valueReference="78" description="Virtual-control gain p (nu = -p xi1 + z2), y channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_z" valueReference="79" description="Virtual-control gain p (nu = -p xi1 + z2), z channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_phi" valueReference="80" description="Control gain k of the second error xi2, roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_theta" valueReference="81" description="Control gain k of the second error xi2, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_psi" valueReference="82" description="Control gain k of the second error xi2, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_x" valueReference="83" description="Control gain k of the second error xi2, x channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_y" valueReference="84" description="Control gain k of the second error xi2, y channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="k_z" valueReference="85" description="Control gain k of the second error xi2, z channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_phi" valueReference="86" description="High-gain observer gain beta1, roll channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_theta" valueReference="87" description="High-gain observer gain beta1, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_psi" valueReference="88" description="High-gain observer gain beta1, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_x" valueReference="89" description="High-gain observer gain beta1, x channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_y" valueReference="90" description="High-gain observer gain beta1, y channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta1_z" valueReference="91" description="High-gain observer gain beta1, z channel" causality="parameter" variability="fixed">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_phi" valueReference="92" description="High-gain observer gain beta2, roll channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_theta" valueReference="93" description="High-gain observer gain beta2, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_psi" valueReference="94" description="High-gain observer gain beta2, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_x" valueReference="95" description="High-gain observer gain beta2, x channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_y" valueReference="96" description="High-gain observer gain beta2, y channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta2_z" valueReference="97" description="High-gain observer gain beta2, z channel" causality="parameter" variability="fixed">
      <Real unit="1" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_phi" valueReference="98" description="High-gain observer parameter eps (&gt; 0), roll channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_theta" valueReference="99" description="High-gain observer parameter eps (&gt; 0), pitch channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_psi" valueReference="100" description="High-gain observer parameter eps (&gt; 0), yaw channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_x" valueReference="101" description="High-gain observer parameter eps (&gt; 0), x channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_y" valueReference="102" description="High-gain observer parameter eps (&gt; 0), y channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_z" valueReference="103" description="High-gain observer parameter eps (&gt; 0), z channel" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_phi" valueReference="104" description="Command-filter (Levant) gain m1, roll channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(rad)/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_theta" valueReference="105" description="Command-filter (Levant) gain m1, pitch channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(rad)/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_psi" valueReference="106" description="Command-filter (Levant) gain m1, yaw channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(rad)/s" start="5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_x" valueReference="107" description="Command-filter (Levant) gain m1, x channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(m)/s" start="1.5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_y" valueReference="108" description="Command-filter (Levant) gain m1, y channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(m)/s" start="1.5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1_z" valueReference="109" description="Command-filter (Levant) gain m1, z channel" causality="parameter" variability="fixed">
      <Real unit="sqrt(m)/s" start="1.5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_phi" valueReference="110" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), roll channel" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_theta" valueReference="111" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), pitch channel" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_psi" valueReference="112" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), yaw channel" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_x" valueReference="113" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), x channel" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_y" valueReference="114" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), y channel" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="m2_z" valueReference="115" description="Command-filter (Levant) gain m2 (must exceed the reference&apos;s max |r&apos;&apos;|), z channel" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_phi" valueReference="116" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_theta" valueReference="117" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_psi" valueReference="118" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_x" valueReference="119" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), x channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_y" valueReference="120" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), y channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_z" valueReference="121" description="Disturbance-observer gain lambda (d_hat&apos; = lambda (d - d_hat)), z channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="122" description="Time constant of the dynamic-surface filters (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="123" description="Nominal mass (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.65" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_length" valueReference="124" description="Nominal arm length l (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.235" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_coeff" valueReference="125" description="Nominal thrust coefficient b (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="N.s2" start="2.98e-6" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_coeff" valueReference="126" description="Nominal rotor torque coefficient d (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" start="7.5e-7" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_inertia" valueReference="127" description="Nominal rotor inertia Jr (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="3.357e-5" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ix" valueReference="128" description="Nominal roll inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0075" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Iy" valueReference="129" description="Nominal pitch inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0075" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="130" description="Nominal yaw inertia (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.0013" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ax" valueReference="131" description="Nominal linear drag coefficient x (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Ay" valueReference="132" description="Nominal linear drag coefficient y (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="Az" valueReference="133" description="Nominal linear drag coefficient z (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg/s" start="0.25" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="134" description="Gravity (controller&apos;s model, Table 1)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_min" valueReference="135" description="Lowest rotor speed commanded" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_max" valueReference="136" description="Highest rotor speed commanded" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1500" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="tilt_max" valueReference="137" description="Tilt limit of the coupling (angle between thrust and vertical)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.5" min="0" max="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="accel_z_min" valueReference="138" description="Lower limit of U_z + g in the coupling (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="accel_z_max" valueReference="139" description="Upper limit of U_z + g in the coupling" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="19.62" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="max_internal_step" valueReference="140" description="Longest internal step of the observers and filters within a communication step" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_phi" valueReference="141" description="PID baseline, proportional gain, roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="400" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_theta" valueReference="142" description="PID baseline, proportional gain, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="400" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_psi" valueReference="143" description="PID baseline, proportional gain, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="100" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_x" valueReference="144" description="PID baseline, proportional gain, x channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_y" valueReference="145" description="PID baseline, proportional gain, y channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kp_z" valueReference="146" description="PID baseline, proportional gain, z channel" causality="parameter" variability="fixed">
      <Real unit="1/s2" start="4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_phi" valueReference="147" description="PID baseline, integral gain, roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="400" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_theta" valueReference="148" description="PID baseline, integral gain, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="400" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_psi" valueReference="149" description="PID baseline, integral gain, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="50" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_x" valueReference="150" description="PID baseline, integral gain, x channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_y" valueReference="151" description="PID baseline, integral gain, y channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_ki_z" valueReference="152" description="PID baseline, integral gain, z channel" causality="parameter" variability="fixed">
      <Real unit="1/s3" start="2" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_phi" valueReference="153" description="PID baseline, derivative gain, roll channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="40" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_theta" valueReference="154" description="PID baseline, derivative gain, pitch channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="40" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_psi" valueReference="155" description="PID baseline, derivative gain, yaw channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="20" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_x" valueReference="156" description="PID baseline, derivative gain, x channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="3" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_y" valueReference="157" description="PID baseline, derivative gain, y channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="3" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pid_kd_z" valueReference="158" description="PID baseline, derivative gain, z channel" causality="parameter" variability="fixed">
      <Real unit="1/s" start="3" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_phi" valueReference="159" description="High-gain observer eps in use (adaptive: max(eps_phi, c sqrt(sigma_hat_phi))), roll channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_theta" valueReference="160" description="High-gain observer eps in use (adaptive: max(eps_theta, c sqrt(sigma_hat_theta))), pitch channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_psi" valueReference="161" description="High-gain observer eps in use (adaptive: max(eps_psi, c sqrt(sigma_hat_psi))), yaw channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_x" valueReference="162" description="High-gain observer eps in use (adaptive: max(eps_x, c sqrt(sigma_hat_x))), x channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_y" valueReference="163" description="High-gain observer eps in use (adaptive: max(eps_y, c sqrt(sigma_hat_y))), y channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="eps_hat_z" valueReference="164" description="High-gain observer eps in use (adaptive: max(eps_z, c sqrt(sigma_hat_z))), z channel" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_phi" valueReference="165" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), roll channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_theta" valueReference="166" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), pitch channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_psi" valueReference="167" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), yaw channel" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_x" valueReference="168" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), x channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_y" valueReference="169" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), y channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_hat_z" valueReference="170" description="Measurement-noise standard deviation estimated from the samples (model-corrected second differences), z channel" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="hgo_c_pos" valueReference="171" description="Adaptive HGO gain of the position channels: eps = max(eps_*, hgo_c_pos sqrt(sigma_hat)); 0: fixed eps_* (the paper)" causality="parameter" variability="fixed">
      <Real unit="s/sqrt(m)" start="0.35" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="hgo_c_att" valueReference="172" description="Adaptive HGO gain of the attitude channels: eps = max(eps_*, hgo_c_att sqrt(sigma_hat)); 0: fixed eps_* (the paper)" causality="parameter" variability="fixed">
      <Real unit="s/sqrt(rad)" start="0.3" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="hgo_noise_tau" valueReference="173" description="Time constant of the noise-variance filter of the adaptive HGO (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="2" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="171" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
