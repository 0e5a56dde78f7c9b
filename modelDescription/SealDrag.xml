<?xml version="1.0" encoding="UTF-8"?>
<!-- The one declaration of SealDrag's variables and the single source of every fact about
     its parameters (name, vr, type, default = start, range or items, unit, description).
     build.rs reads it and generates the value-reference constants, the variable table, the
     input/output name lists, and sealdrag::seal::SealParams itself (the parameters of vr 100+,
     src/param_table.rs); the packaged modelDescription.xml is this file with the guid
     placeholder replaced by a hash of this file's content (build.rs). New parameters go at the
     end so that the value references hosts have stored stay valid. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SealDrag"
  guid="@CONTENT_GUID@"
  description="Piston/rectangular-seal mixed-lubrication contact with stick/slip rollback: friction on the caliper piston and seal retraction (disc-brake drag)"
  author="sealdrag team"
  version="0.7.0"
  license="MIT"
  generationTool="sealdrag"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SealDrag"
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
    <Unit name="1/Pa">
      <BaseUnit kg="-1" m="1" s="2"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" offset="-273.15"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-06"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="SolverKind" description="The coupled seal solver">
      <Enumeration>
        <Item name="fast" value="0" description="The Newton iteration alone, on one column when the seal is axisymmetric (default)"/>
        <Item name="reference_sor" value="1" description="The paper's point-SOR scheme for the Reynolds pressure inside the same Newton iteration (the reference)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FlowModel" description="How the Reynolds flow gap follows from the rough gap">
      <Enumeration>
        <Item name="expected_gap" value="0" description="The expected gap E[(h - z)+] wherever any cell is open, blended into the floor (default)"/>
        <Item name="percolation" value="1" description="Bruggeman effective-medium conductance of the rough gap: zero below the percolation threshold h = 0 (open fraction 1/2), plus the floor"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: inputs outside the physics' validity range (clamped)"/>
    <Category name="logStatusDiscard" description="A step the seal solver could not complete (fmi2Discard)"/>
    <Category name="logStatusError" description="Errors: illegal call sequence, bad value references, rejected values"/>
    <Category name="logStatusFatal" description="Internal faults"/>
    <Category name="logSolver" description="Seal solver: iterations and residual per step"/>
    <Category name="logAll" description="Everything, including each FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="piston_velocity" valueReference="0" causality="input" variability="continuous" description="Caliper piston velocity, positive towards the disc (extension); a brake piston moves at most a few cm/s, and the contact solve is checked to hold within +-0.2 m/s at any step size">
      <Real unit="m/s" displayUnit="mm/s" start="0" min="-0.2" max="0.2"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="seal_pressure" valueReference="1" causality="input" variability="continuous" description="Brake-fluid (caliper) pressure at the seal, gauge">
      <Real unit="Pa" displayUnit="MPa" start="0" min="-101325" max="30000000"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="seal_temperature" valueReference="2" causality="input" variability="continuous" description="Seal temperature; the modulus law is valid 23-135 degC (296.15-408.15 K), accepted -40 to 200 degC (233.15-473.15 K); outside 23-135 degC E(T) is evaluated at the nearest end of its range and the call returns fmi2Warning">
      <Real unit="K" displayUnit="degC" start="296.15" min="233.15" max="473.15"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="friction_force" valueReference="3" causality="output" variability="continuous" description="Force of the seal on the piston, positive towards the disc (elastic force while stuck, kinetic friction while sliding)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="retraction" valueReference="4" causality="output" variability="continuous" description="How far the piston has come back from its furthest extension in the current stroke">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="restoring_force" valueReference="5" causality="output" variability="continuous" description="Breakaway friction at the start of the current/last extension">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="sliding_resistance" valueReference="6" causality="output" variability="continuous" description="Largest friction magnitude during the current/last retraction">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="film_ratio_min" valueReference="7" causality="output" variability="continuous" description="Smallest film thickness ratio h/sigma over the contact">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="film_ratio_mean" valueReference="8" causality="output" variability="continuous" description="Mean film thickness ratio h/sigma over the contact">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="asperity_load_share" valueReference="9" causality="output" variability="continuous" description="Share of the contact load carried by asperities">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="stuck" valueReference="10" causality="output" variability="discrete" description="True while the seal grips the piston (stick phase)">
      <Boolean/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="wear_depth_max" valueReference="11" causality="output" variability="continuous" description="Largest wear depth on the seal surface">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="solver_iterations" valueReference="12" causality="output" variability="discrete" description="Iterations of the coupled seal solver in the last step">
      <Integer/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="seal_deflection" valueReference="13" causality="output" variability="continuous" description="Axial deflection of the seal's contact band (stick/slip state), positive towards the disc: the rollback it stores">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="breakaway_force" valueReference="14" causality="output" variability="continuous" description="Breakaway (maximum static) friction at this step's pressure, speed and temperature (magnitude)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- SealParams: vr 100+ -->
    <!-- 16 --><ScalarVariable name="piston_diameter_m" valueReference="100" causality="parameter" variability="fixed" initial="exact" description="piston outer diameter D_rod (Table 3)">
      <Real unit="m" start="0.05" min="0.001" max="1"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="piston_inner_diameter_m" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="piston inner diameter d_rod, eq. 21 (Table 3)">
      <Real unit="m" start="0.047" min="0" max="1"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="cylinder_inner_diameter_m" valueReference="102" causality="parameter" variability="fixed" initial="exact" description="cylinder inner diameter; radial seal section = (D_cyl - D)/2 (Table 3)">
      <Real unit="m" start="0.06" min="0.001" max="1"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="seal_width_m" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="seal axial width W (Table 3)">
      <Real unit="m" start="0.0035" min="0.0001" max="0.1"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="seal_squeeze" valueReference="104" causality="parameter" variability="fixed" initial="exact" description="installation squeeze s = interference/radial section, eq. 19 eps_z = -s; default 0.20 identified from the paper's restoring force 58-63 N at p&lt;=0 (Sec. 5.2), upper end of practice 10-20 % (Parker ORD 5700)">
      <Real unit="1" start="0.2" min="0" max="0.5"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="seal_circumferential_strain" valueReference="105" causality="parameter" variability="fixed" initial="exact" description="circumferential stretch eps_y of eq. 19 (assumed)">
      <Real unit="1" start="0.01" min="-0.1" max="0.2"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="seal_chamfer_radius_m" valueReference="106" causality="parameter" variability="fixed" initial="exact" description="seal edge chamfer radius r (eq. 34) = edge fall-off length of p_sc">
      <Real unit="m" start="0.0003" min="1e-6" max="0.01"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="contact_pressure_tilt" valueReference="107" causality="parameter" variability="fixed" initial="exact" description="linear tilt of p_sc(y), > 0 = higher on the fluid side">
      <Real unit="1" start="0.3" min="-0.9" max="0.9"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="piston_youngs_modulus_pa" valueReference="108" causality="parameter" variability="fixed" initial="exact" description="piston/cylinder Young's modulus (Table 3)">
      <Real unit="Pa" start="207000000000" min="1000000000" max="10000000000000"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="piston_poisson_ratio" valueReference="109" causality="parameter" variability="fixed" initial="exact" description="piston/cylinder Poisson ratio (Table 3)">
      <Real unit="1" start="0.3" min="0" max="0.499"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="piston_thermal_expansion_per_k" valueReference="110" causality="parameter" variability="fixed" initial="exact" description="piston thermal expansion coefficient (Table 3)">
      <Real unit="1/K" start="1.2e-5" min="0" max="0.001"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="seal_thermal_expansion_per_k" valueReference="111" causality="parameter" variability="fixed" initial="exact" description="seal thermal expansion coefficient (Table 3)">
      <Real unit="1/K" start="0.0002" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="seal_poisson_ratio" valueReference="112" causality="parameter" variability="fixed" initial="exact" description="seal Poisson ratio (Table 3)">
      <Real unit="1" start="0.49" min="0" max="0.4999"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="seal_modulus_factor" valueReference="113" causality="parameter" variability="fixed" initial="exact" description="factor on E(T) = 7.1717 - 0.01364 T MPa (sensitivity)">
      <Real unit="1" start="1" min="0.1" max="10"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="reference_temperature_c" valueReference="114" causality="parameter" variability="fixed" initial="exact" description="installation (reference) temperature theta_0">
      <Real unit="degC" start="23" min="-40" max="135"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="seal_roughness_m" valueReference="115" causality="parameter" variability="fixed" initial="exact" description="seal RMS roughness sigma_1 (Table 3)">
      <Real unit="m" start="1.67e-6" min="1e-9" max="0.0001"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="piston_roughness_m" valueReference="116" causality="parameter" variability="fixed" initial="exact" description="piston RMS roughness sigma_2 (Table 3)">
      <Real unit="m" start="2.3e-7" min="0" max="0.0001"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="asperity_radius_m" valueReference="117" causality="parameter" variability="fixed" initial="exact" description="asperity summit radius R (assumed)">
      <Real unit="m" start="1e-5" min="1e-8" max="0.01"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="asperity_density_radius_roughness" valueReference="118" causality="parameter" variability="fixed" initial="exact" description="GW eta*beta*sigma (assumed, 0.03-0.05 typical)">
      <Real unit="1" start="0.05" min="0.0001" max="1"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="roughness_realisation_scale" valueReference="119" causality="parameter" variability="fixed" initial="exact" description="node-level roughness realisation amplitude / sigma (eq. 6), 0 = off">
      <Real unit="1" start="0" min="0" max="3"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="roughness_seed" valueReference="120" causality="parameter" variability="fixed" initial="exact" description="seed of the roughness realisation">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="dry_friction_coefficient" valueReference="121" causality="parameter" variability="fixed" initial="exact" description="dry friction coefficient f_c (Table 3)">
      <Real unit="1" start="0.06" min="0" max="1"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="wear_coefficient" valueReference="122" causality="parameter" variability="fixed" initial="exact" description="Archard dry wear coefficient k_0, eq. 26 (assumed)">
      <Real unit="1" start="1e-5" min="0" max="1"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="seal_hardness_pa" valueReference="123" causality="parameter" variability="fixed" initial="exact" description="seal surface hardness H_m, eq. 25 (assumed)">
      <Real unit="Pa" start="10000000" min="100000" max="10000000000"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="fluid_density_kg_per_m3" valueReference="124" causality="parameter" variability="fixed" initial="exact" description="brake fluid density (Table 3)">
      <Real unit="kg/m3" start="850" min="100" max="3000"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="fluid_bulk_modulus_pa" valueReference="125" causality="parameter" variability="fixed" initial="exact" description="brake fluid bulk modulus (Table 3); Dowson-Higginson c_a = 1/K">
      <Real unit="Pa" start="1700000000" min="10000000" max="1e18"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="fluid_density_cb_per_pa" valueReference="126" causality="parameter" variability="fixed" initial="exact" description="Dowson-Higginson density constant c_b (standard value)">
      <Real unit="1/Pa" start="1.7e-9" min="0" max="1e-6"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="fluid_viscosity_m40_m2_per_s" valueReference="127" causality="parameter" variability="fixed" initial="exact" description="kinematic viscosity at -40 degC (DOT 4, FMVSS 116)">
      <Real unit="m2/s" start="0.0015" min="1e-6" max="0.1"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="fluid_viscosity_100_m2_per_s" valueReference="128" causality="parameter" variability="fixed" initial="exact" description="kinematic viscosity at 100 degC (DOT 4, FMVSS 116)">
      <Real unit="m2/s" start="2e-6" min="1e-7" max="0.001"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="fluid_viscosity_factor" valueReference="129" causality="parameter" variability="fixed" initial="exact" description="factor on the fluid viscosity (sensitivity)">
      <Real unit="1" start="1" min="0.01" max="100"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="pressure_viscosity_coefficient_per_pa" valueReference="130" causality="parameter" variability="fixed" initial="exact" description="pressure-viscosity coefficient alpha (assumed)">
      <Real unit="1/Pa" start="1e-8" min="0" max="1e-7"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="cavitation_pressure_pa" valueReference="131" causality="parameter" variability="fixed" initial="exact" description="cavitation (gauge) pressure of the film (Christopherson); very negative = off">
      <Real unit="Pa" start="-101325" min="-1e12" max="0"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="seal_shear_stiffness_n_per_m" valueReference="132" causality="parameter" variability="fixed" initial="exact" description="seal axial shear stiffness k_t; 0 = G(T)*pi*D*W/section">
      <Real unit="N/m" start="0" min="0" max="10000000000"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="grid_nx" valueReference="133" causality="parameter" variability="fixed" initial="exact" description="circumferential grid cells (paper 40)">
      <Integer start="40" min="1" max="2048"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="grid_ny" valueReference="134" causality="parameter" variability="fixed" initial="exact" description="axial grid cells (paper 20)">
      <Integer start="20" min="2" max="2048"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="solver" valueReference="135" causality="parameter" variability="fixed" initial="exact" description="coupled solver">
      <Enumeration declaredType="SolverKind" start="0"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="tolerance" valueReference="136" causality="parameter" variability="fixed" initial="exact" description="film convergence tolerance eps_h (max change / sigma; paper 1e-4)">
      <Real unit="1" start="0.0001" min="1e-12" max="0.1"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="max_iterations" valueReference="137" causality="parameter" variability="fixed" initial="exact" description="maximum coupled (outer) iterations">
      <Integer start="300" min="1" max="1000000"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="reynolds_sor_factor" valueReference="138" causality="parameter" variability="fixed" initial="exact" description="SOR factor of the Reynolds sweeps (paper beta_h = 1.59)">
      <Real unit="1" start="1.59" min="0.05" max="1.99"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="linear_tolerance" valueReference="139" causality="parameter" variability="fixed" initial="exact" description="relative tolerance of the linear (SOR) solves">
      <Real unit="1" start="1e-9" min="1e-15" max="0.01"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="linear_max_sweeps" valueReference="140" causality="parameter" variability="fixed" initial="exact" description="maximum SOR sweeps per linear solve">
      <Integer start="200000" min="1" max="100000000"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="film_relaxation" valueReference="141" causality="parameter" variability="fixed" initial="exact" description="relaxation of the film update (eq. 36), &lt;= 1">
      <Real unit="1" start="1" min="0.01" max="1"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="film_gap_floor_ratio" valueReference="142" causality="parameter" variability="fixed" initial="exact" description="floor of the Reynolds flow gap / sigma (numerical guard)">
      <Real unit="1" start="0.01" min="1e-6" max="1"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="groove_chamfer_width_m" valueReference="143" causality="parameter" variability="fixed" initial="exact" description="axial width w of the groove roll-back chamfer at the bore; 0 = square groove (assumed 0.4 mm, SAE 2002-01-0927)">
      <Real unit="m" start="0.0004" min="0" max="0.005"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="groove_chamfer_angle_deg" valueReference="144" causality="parameter" variability="fixed" initial="exact" description="angle of the groove roll-back chamfer to the bore axis (assumed 20 deg, SAE 2002-01-0927)">
      <Real unit="deg" start="20" min="1" max="89"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="flow_model" valueReference="145" causality="parameter" variability="fixed" initial="exact" description="Reynolds flow gap: expected gap, or percolation (effective-medium conductance, sealed below the threshold)">
      <Enumeration declaredType="FlowModel" start="0"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="film_lag_max_s" valueReference="146" causality="parameter" variability="fixed" initial="exact" description="longest time between two film solves (multi-rate stepping: the film's friction extrapolated in between under an error control); 0 = solve the film in every step">
      <Real unit="s" start="0.005" min="0" max="0.1"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="film_lag_tolerance" valueReference="147" causality="parameter" variability="fixed" initial="exact" description="relative tolerance of the multi-rate film stepping on the extrapolated friction (plus 0.01 N)">
      <Real unit="1" start="0.001" min="1e-06" max="0.1"/>
    </ScalarVariable>
    <!-- 64 --><ScalarVariable name="stroke_travel_hysteresis_m" valueReference="148" causality="parameter" variability="fixed" initial="exact" description="travel that starts a new extension (forward from the lowest point of the retraction) or a retraction (back from the furthest point): strokes by travel, not by the sign of a velocity that is numerically zero (50 um: above the 21 um a 0.75 kg piston rebounds forward against the seal after a 50 ms release from 2 MPa, under half the 0.12 mm clearance every new apply travels before its pads touch; a re-apply against pads that still touch is a pressure rise)">
      <Real unit="m" displayUnit="um" start="5e-05" min="0" max="0.0001"/>
    </ScalarVariable>
    <!-- 65 --><ScalarVariable name="stroke_pressure_rise_pa" valueReference="149" causality="parameter" variability="fixed" initial="exact" description="pressure rise above the lowest pressure of a retraction that starts a new extension (a re-apply against a pad that holds the piston; 50 kPa: 7 times the 7 kPa the pressure rings at the end of a release, a sixth of a light application)">
      <Real unit="Pa" displayUnit="MPa" start="50000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 66 --><ScalarVariable name="seal_shear_stiffness_factor" valueReference="150" causality="parameter" variability="fixed" initial="exact" description="factor on the seal shear stiffness k_t, whether given (seal_shear_stiffness_n_per_m) or derived from G(T) and the geometry: the tolerance studies' handle on the stored rollback F_b/k_t">
      <Real unit="1" start="1" min="0.1" max="10"/>
    </ScalarVariable>
    <!-- 67 --><ScalarVariable name="film_lag_rest_max_s" valueReference="151" causality="parameter" variability="fixed" initial="exact" description="longest time between two film solves while the seal is at rest (stuck, held at its limit, or creeping) and the pressure and temperature hold; while they move, the lag at rest is capped at the time they take to move by 5 kPa or 0.05 K, and never below film_lag_max_s; 0 = solve the film in every step at rest (film_lag_max_s = 0 solves every step whatever this is)">
      <Real unit="s" start="0.05" min="0" max="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
