<?xml version="1.0" encoding="UTF-8"?>
<!-- The one declaration of BrakeHydraulics' variables (see SealDrag.xml): the parameters of
     vr 100+ generate sealdrag::hydraulics::HydraulicParams (src/param_table.rs). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BrakeHydraulics"
  guid="@CONTENT_GUID@"
  description="Reference disc-brake hydraulics: pedal, master cylinder, line and hose, caliper piston, pads; braking and residual drag torque"
  author="sealdrag team"
  version="0.7.0"
  license="MIT"
  generationTool="sealdrag"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="BrakeHydraulics"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="m3/Pa">
      <BaseUnit kg="-1" m="4" s="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-06"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="CaliperLayout" description="How the caliper's pad/disc gaps are modelled">
      <Enumeration>
        <Item name="floating" value="0" description="A pad_clearance gap on each side; the housing slides on its guide pins (default)"/>
        <Item name="lumped" value="1" description="One gap of pad_clearance on the piston side, the outer pad resting on the disc unloaded (the paper's Amesim layout, Table 1 Component 2)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="A step the integrator could not complete (fmi2Discard)"/>
    <Category name="logStatusError" description="Errors: illegal call sequence, bad value references, rejected values"/>
    <Category name="logStatusFatal" description="Internal faults"/>
    <Category name="logSolver" description="Integrator: steps and rejections per communication step"/>
    <Category name="logAll" description="Everything, including each FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="pedal_travel" valueReference="0" causality="input" variability="continuous" description="Brake pedal travel">
      <Real unit="m" displayUnit="mm" start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="seal_force" valueReference="1" causality="input" variability="continuous" description="Force of the seal on the caliper piston, positive towards the disc (from SealDrag.friction_force)">
      <Real unit="N" start="0" min="-100000" max="100000"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="piston_velocity" valueReference="2" causality="output" variability="continuous" description="Caliper piston velocity, positive towards the disc">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="piston_displacement" valueReference="3" causality="output" variability="continuous" description="Caliper piston displacement, positive towards the disc">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="caliper_pressure" valueReference="4" causality="output" variability="continuous" description="Caliper (seal) fluid pressure, gauge">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="brake_clearance" valueReference="5" causality="output" variability="continuous" description="Single-side pad/disc clearance; negative when the pad is compressed against the disc">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="pad_contact_force" valueReference="6" causality="output" variability="continuous" description="Pad/disc contact force">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="braking_torque" valueReference="7" causality="output" variability="continuous" description="Braking torque mu*F*R_e (paper eq. 1)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="drag_torque" valueReference="8" causality="output" variability="continuous" description="Residual drag torque (paper eq. 2)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="residual_pressure" valueReference="9" causality="output" variability="continuous" description="Residual caliper pressure">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="outer_clearance" valueReference="11" causality="output" variability="continuous" description="Outer (finger-side) pad/disc clearance; negative = pad compressed">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="brake_clearance_double" valueReference="12" causality="output" variability="continuous" description="Double-sided clearance: inner plus outer pad/disc gap (paper Table 6)">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="use_internal_seal_spring" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Use the paper's internal seal spring (Table 1: 1.07e7 N/m) instead of the seal_force input, so the FMU runs alone">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- HydraulicParams: vr 100+ -->
    <!-- 14 --><ScalarVariable name="pedal_ratio" valueReference="100" causality="parameter" variability="fixed" initial="exact" description="pedal travel / master-cylinder piston travel">
      <Real unit="1" start="4" min="1" max="20"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="master_cylinder_diameter" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="master-cylinder piston diameter (Table 1)">
      <Real unit="m" start="0.02381" min="0.005" max="0.1"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="master_cylinder_free_travel" valueReference="102" causality="parameter" variability="fixed" initial="exact" description="master piston travel until the compensating port closes">
      <Real unit="m" start="0.001" min="0" max="0.02"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="master_cylinder_dead_volume" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="master-cylinder dead volume (Table 1)">
      <Real unit="m3" start="3.5e-5" min="1e-7" max="0.001"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="compensating_port_conductance" valueReference="104" causality="parameter" variability="fixed" initial="exact" description="conductance of the open compensating port / cup recuperation">
      <Real unit="m3/(s.Pa)" start="1e-8" min="1e-14" max="1e-7"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="reservoir_pressure" valueReference="105" causality="parameter" variability="fixed" initial="exact" description="gauge pressure of the reservoir (head)">
      <Real unit="Pa" start="2500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="compensating_port_closed" valueReference="106" causality="parameter" variability="fixed" initial="exact" description="true = compensating port held closed (no pushrod free play), false = opens on release">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="residual_valve_pressure" valueReference="107" causality="parameter" variability="fixed" initial="exact" description="residual check valve setting above the reservoir head (drum ~48 kPa, disc 0)">
      <Real unit="Pa" start="0" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="fluid_thermal_expansion" valueReference="108" causality="parameter" variability="fixed" initial="exact" description="cubical thermal expansion of the brake fluid">
      <Real unit="1/K" start="0.0009" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="fluid_temperature_rise" valueReference="109" causality="parameter" variability="fixed" initial="exact" description="temperature rise of the caliper-side fluid during braking">
      <Real unit="K" start="0" min="0" max="200"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="fluid_heating_time" valueReference="110" causality="parameter" variability="fixed" initial="exact" description="applied-pedal time over which the fluid temperature rise builds up">
      <Real unit="s" start="10" min="0.001" max="10000"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="hard_line_inner_diameter" valueReference="111" causality="parameter" variability="fixed" initial="exact" description="hard line inner diameter (Table 1)">
      <Real unit="m" start="0.0033" min="0.001" max="0.02"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="hard_line_wall_thickness" valueReference="112" causality="parameter" variability="fixed" initial="exact" description="hard line wall thickness (Table 1)">
      <Real unit="m" start="0.00071" min="0.0001" max="0.01"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="hard_line_youngs_modulus" valueReference="113" causality="parameter" variability="fixed" initial="exact" description="hard line Young's modulus (steel)">
      <Real unit="Pa" start="207000000000" min="1000000000" max="1000000000000"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="hard_line_length" valueReference="114" causality="parameter" variability="fixed" initial="exact" description="hard line length">
      <Real unit="m" start="1.5" min="0" max="20"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="hose_inner_diameter" valueReference="115" causality="parameter" variability="fixed" initial="exact" description="hose inner diameter (Table 1)">
      <Real unit="m" start="0.0032" min="0.001" max="0.02"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="hose_youngs_modulus" valueReference="116" causality="parameter" variability="fixed" initial="exact" description="hose wall Young's modulus (Table 1)">
      <Real unit="Pa" start="5000000000" min="1000000" max="1000000000000"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="hose_wall_thickness" valueReference="117" causality="parameter" variability="fixed" initial="exact" description="effective thin-wall hose wall thickness">
      <Real unit="m" start="0.001" min="0.0001" max="0.02"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="hose_length" valueReference="118" causality="parameter" variability="fixed" initial="exact" description="hose length">
      <Real unit="m" start="0.4" min="0" max="10"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="fluid_density" valueReference="119" causality="parameter" variability="fixed" initial="exact" description="brake-fluid density (Table 1)">
      <Real unit="kg/m3" start="850" min="500" max="2000"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="fluid_bulk_modulus" valueReference="120" causality="parameter" variability="fixed" initial="exact" description="brake-fluid bulk modulus (Table 1)">
      <Real unit="Pa" start="1700000000" min="100000000" max="10000000000"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="fluid_kinematic_viscosity" valueReference="121" causality="parameter" variability="fixed" initial="exact" description="brake-fluid kinematic viscosity (line resistance)">
      <Real unit="m2/s" start="1.5e-5" min="1e-7" max="0.01"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="caliper_dead_volume" valueReference="122" causality="parameter" variability="fixed" initial="exact" description="caliper dead volume (Table 1)">
      <Real unit="m3" start="3.5e-5" min="1e-7" max="0.001"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="caliper_piston_diameter" valueReference="123" causality="parameter" variability="fixed" initial="exact" description="caliper piston diameter (Table 1)">
      <Real unit="m" start="0.0667" min="0.01" max="0.2"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="caliper_piston_mass" valueReference="124" causality="parameter" variability="fixed" initial="exact" description="caliper piston mass incl. inner pad (Table 1)">
      <Real unit="kg" start="0.75" min="0.01" max="10"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="seal_stiffness" valueReference="125" causality="parameter" variability="fixed" initial="exact" description="internal seal spring stiffness K_c (Table 1)">
      <Real unit="N/m" start="10700000" min="0" max="10000000000"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="piston_damping" valueReference="126" causality="parameter" variability="fixed" initial="exact" description="viscous damping of the piston in its bore">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="pad_clearance" valueReference="127" causality="parameter" variability="fixed" initial="exact" description="single-side pad/disc clearance, each side (Table 1)">
      <Real unit="m" start="0.00012" min="0" max="0.005"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="caliper_layout" valueReference="128" causality="parameter" variability="fixed" initial="exact" description="caliper layout">
      <Enumeration declaredType="CaliperLayout" start="0"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="pad_contact_stiffness" valueReference="129" causality="parameter" variability="fixed" initial="exact" description="pad contact stiffness K_p per pad (Table 1)">
      <Real unit="N/m" start="34000000" min="100000" max="10000000000"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="pad_contact_damping" valueReference="130" causality="parameter" variability="fixed" initial="exact" description="pad contact damping per pad">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="caliper_stiffness" valueReference="131" causality="parameter" variability="fixed" initial="exact" description="caliper stiffness K_t (Table 2, N/m)">
      <Real unit="N/m" start="125000000" min="100000" max="100000000000"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="caliper_mass" valueReference="132" causality="parameter" variability="fixed" initial="exact" description="total caliper mass, two equal masses">
      <Real unit="kg" start="3" min="0.1" max="50"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="caliper_damping" valueReference="133" causality="parameter" variability="fixed" initial="exact" description="damping across the caliper spring">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="pad_groove_friction" valueReference="134" causality="parameter" variability="fixed" initial="exact" description="pad-in-groove sliding resistance f_s per pad (Table 2)">
      <Real unit="N" start="12" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="guide_pin_friction" valueReference="135" causality="parameter" variability="fixed" initial="exact" description="guide-pin sliding resistance f_x (Table 2)">
      <Real unit="N" start="8" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="presliding_displacement" valueReference="136" causality="parameter" variability="fixed" initial="exact" description="elastic pre-sliding displacement of the sliding resistances">
      <Real unit="m" start="1e-6" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="pad_friction_coefficient" valueReference="137" causality="parameter" variability="fixed" initial="exact" description="pad/disc friction coefficient mu (Table 2)">
      <Real unit="1" start="0.38" min="0" max="2"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="effective_radius" valueReference="138" causality="parameter" variability="fixed" initial="exact" description="effective braking radius R_e (Table 2)">
      <Real unit="m" start="0.1" min="0.01" max="1"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="friction_faces" valueReference="139" causality="parameter" variability="fixed" initial="exact" description="rubbing faces in the torque: 2 both pads, 1 eq. 1 literally">
      <Integer start="2" min="1" max="2"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="other_wheels_compliance" valueReference="140" causality="parameter" variability="fixed" initial="exact" description="lumped compliance of the other wheels on the master cylinder">
      <Real unit="m3/Pa" start="0" min="0" max="1e-9"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="max_substep" valueReference="141" causality="parameter" variability="fixed" initial="exact" description="largest internal implicit-Euler sub-step">
      <Real unit="s" start="5e-5" min="1e-7" max="0.001"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="pressure_drive" valueReference="142" causality="parameter" variability="fixed" initial="exact" description="false = pedal_travel drives the master cylinder, true = its pressure follows pressure_demand">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="pressure_demand" valueReference="13" causality="input" variability="continuous" description="Pushrod pressure demand, gauge: the master-cylinder pressure follows it when pressure_drive = 1 (pedal_travel is then unused)">
      <Real unit="Pa" displayUnit="MPa" start="0" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="master_piston_travel" valueReference="14" causality="output" variability="continuous" description="Master-cylinder piston travel (pedal travel / pedal_ratio; under pressure drive the travel the demanded pressure takes)">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="outer_pad_contact_force" valueReference="15" causality="output" variability="continuous" description="Outer (finger-side) pad/disc contact force">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="substep_tolerance" valueReference="143" causality="parameter" variability="fixed" initial="exact" description="0: every sub-step is max_substep long; above 0: sub-steps from max_substep up to the whole communication step, each as long as step doubling keeps its displacements and pressures (as displacements) within this per sub-step">
      <Real unit="m" start="0" min="0" max="1e-6"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
