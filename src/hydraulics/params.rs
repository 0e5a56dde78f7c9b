//! Parameters of the reference brake hydraulic model: paper Table 1 and Table 2 where the paper
//! gives a value, otherwise a default whose reason is stated in `docs/hydraulics.md`.
//! All values SI (m, kg, s, Pa, N); names carry no unit, the unit is in [`ParamInfo`].

use serde::{Deserialize, Serialize};

use super::HydraulicError;
use crate::seal::ParamInfo;

/// Settings of the implicit integrator (numerics, not physics).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegratorParams {
    /// Largest internal implicit-Euler sub-step [s]; a communication step is split into
    /// `ceil(h / max_substep)` equal sub-steps.
    pub max_substep_s: f64,
    /// Newton iterations per sub-step before the sub-step is halved.
    pub max_newton_iterations: usize,
    /// Times a sub-step may be halved after Newton failure before the step is refused.
    pub max_halvings: usize,
    /// Relative Newton update tolerance (plus the absolute ones in `integrator.rs`).
    pub rel_tolerance: f64,
}

impl Default for IntegratorParams {
    fn default() -> Self {
        Self {
            max_substep_s: 5e-5,
            max_newton_iterations: 25,
            max_halvings: 12,
            rel_tolerance: 1e-10,
        }
    }
}

/// Parameters of [`super::BrakeHydraulics`]. Defaults: paper Table 1 / Table 2 or the stated
/// choice (docs/hydraulics.md, "Parameters").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HydraulicParams {
    /// Use the paper's internal seal spring (Table 1: 1.07e7 N/m on the piston displacement)
    /// instead of the `seal_force` input.
    pub use_internal_seal_spring: bool,
    /// Pedal travel / master-cylinder piston travel [1] (not in the paper: 4.0).
    pub pedal_ratio: f64,
    /// Master-cylinder piston diameter [m] (Table 1: 23.81 mm).
    pub master_cylinder_diameter: f64,
    /// Master-cylinder piston travel until the compensating port closes [m] (not in the paper).
    pub master_cylinder_free_travel: f64,
    /// Master-cylinder dead volume [m³] (Table 1: 35 cm³).
    pub master_cylinder_dead_volume: f64,
    /// Hydraulic conductance of the open compensating port and of the primary-cup recuperation
    /// path [m³/(s·Pa)] (not in the paper).
    pub compensating_port_conductance: f64,
    /// Gauge pressure of the reservoir [Pa]: its head (not in the paper: 2.5 kPa).
    pub reservoir_pressure: f64,
    /// Residual-pressure mechanisms (docs/hydraulics.md "Residual pressure"), all off by default:
    /// the compensating port held closed (1: no pushrod free play, the trapped fluid cannot
    /// return to the reservoir), 0 = open when the pedal is released.
    pub compensating_port_closed: f64,
    /// Setting of a residual check valve above the reservoir head [Pa] (drum practice about
    /// 7 psi = 48 kPa; disc systems have none: 0).
    pub residual_valve_pressure: f64,
    /// Cubical thermal expansion of the brake fluid [1/K] (not in the paper; glycol-ether
    /// DOT 3/4 fluids about 9e-4 /K).
    pub fluid_thermal_expansion: f64,
    /// Temperature rise of the caliper-side fluid during the braking [K] (0 = none; the
    /// assessment derives it from the condition's braking energy, docs/hydraulics.md).
    pub fluid_temperature_rise: f64,
    /// Applied-pedal time over which the fluid temperature rise builds up [s].
    pub fluid_heating_time: f64,
    /// Hard line inner diameter [m] (Table 1: 3.3 mm).
    pub hard_line_inner_diameter: f64,
    /// Hard line wall thickness [m] (Table 1: 0.71 mm).
    pub hard_line_wall_thickness: f64,
    /// Hard line Young's modulus [Pa] (steel, 2.07e11 Pa as Table 3's piston steel).
    pub hard_line_youngs_modulus: f64,
    /// Hard line length [m] (not in the paper: 1.5 m).
    pub hard_line_length: f64,
    /// Hose inner diameter [m] (Table 1: 3.2 mm).
    pub hose_inner_diameter: f64,
    /// Hose wall Young's modulus [Pa] (Table 1: 5000 MPa).
    pub hose_youngs_modulus: f64,
    /// Effective (thin-wall) hose wall thickness [m] (not in the paper: 1.0 mm).
    pub hose_wall_thickness: f64,
    /// Hose length [m] (not in the paper: 0.4 m).
    pub hose_length: f64,
    /// Brake-fluid density [kg/m³] (Table 1: 850).
    pub fluid_density: f64,
    /// Brake-fluid bulk modulus [Pa] (Table 1: 1700 MPa).
    pub fluid_bulk_modulus: f64,
    /// Brake-fluid kinematic viscosity [m²/s] (not in the paper: DOT 4 near 20 °C, 15 mm²/s).
    pub fluid_kinematic_viscosity: f64,
    /// Caliper dead volume [m³] (Table 1: 35 cm³).
    pub caliper_dead_volume: f64,
    /// Caliper piston diameter [m] (Table 1: 66.7 mm).
    pub caliper_piston_diameter: f64,
    /// Caliper piston mass, inner pad included [kg] (Table 1: 0.75 kg).
    pub caliper_piston_mass: f64,
    /// Internal seal spring stiffness [N/m] (Table 1 / Table 2 K_c: 1.07e7).
    pub seal_stiffness: f64,
    /// Viscous damping of the piston relative to its bore [N·s/m] (not in the paper).
    pub piston_damping: f64,
    /// Single-side pad/disc clearance [m] (Table 1: 0.12 mm): on each side of the floating
    /// caliper; the one lumped gap (inner side) of the paper's layout.
    pub pad_clearance: f64,
    /// Caliper layout: 0 = floating (a `pad_clearance` gap on each side, the housing slides
    /// on its guide pins), 1 = lumped (the paper's Amesim layout, Table 1 Component 2: one
    /// gap of `pad_clearance` on the piston side, the outer pad resting on the disc unloaded).
    pub caliper_layout: f64,
    /// Pad contact stiffness per pad [N/m] (Table 1 / Table 2 K_p: 3.4e7).
    pub pad_contact_stiffness: f64,
    /// Pad contact damping per pad [N·s/m] (not in the paper).
    pub pad_contact_damping: f64,
    /// Caliper stiffness K_t between the two caliper masses [N/m] (Table 2: 1.25e8, printed
    /// "N/mm"; N/m is the only plausible unit).
    pub caliper_stiffness: f64,
    /// Total caliper (housing + fingers + outer pad) mass, split into two equal masses [kg]
    /// (not in the paper: 3.0 kg).
    pub caliper_mass: f64,
    /// Damping across the caliper spring K_t [N·s/m] (not in the paper).
    pub caliper_damping: f64,
    /// Sliding resistance of each pad in its groove f_s [N] (Table 2: 12 N).
    pub pad_groove_friction: f64,
    /// Sliding resistance of the guide pins f_x [N] (Table 2: 8 N).
    pub guide_pin_friction: f64,
    /// Elastic pre-sliding displacement of the Coulomb sliding resistances [m] (stick model;
    /// not in the paper: 1 µm).
    pub presliding_displacement: f64,
    /// Pad/disc friction coefficient μ (Table 2: 0.38).
    pub pad_friction_coefficient: f64,
    /// Effective braking radius R_e [m] (Table 2: 0.1 m).
    pub effective_radius: f64,
    /// Number of rubbing faces in the torque (2: both pads; 1: eq. 1 read literally) [1].
    pub friction_faces: f64,
    /// Lumped linear compliance of the other wheels' brakes fed by the master cylinder
    /// [m³/Pa] (not in the paper's single-caliper model: 0).
    pub other_wheels_compliance: f64,
    /// What drives the master cylinder [1]: 0 = the pedal travel input (through
    /// `pedal_ratio`), 1 = the `pressure_demand` input, a pushrod pressure the master-cylinder
    /// pressure follows (a measured pressure trace; docs/hydraulics.md "Pressure drive").
    pub pressure_drive: f64,
    /// Numerics of the implicit integrator.
    pub integrator: IntegratorParams,
}

impl Default for HydraulicParams {
    fn default() -> Self {
        Self {
            use_internal_seal_spring: false,
            pedal_ratio: 4.0,
            master_cylinder_diameter: 23.81e-3,
            master_cylinder_free_travel: 1.0e-3,
            master_cylinder_dead_volume: 35e-6,
            compensating_port_conductance: 1e-8,
            reservoir_pressure: 2.5e3,
            compensating_port_closed: 0.0,
            residual_valve_pressure: 0.0,
            fluid_thermal_expansion: 9e-4,
            fluid_temperature_rise: 0.0,
            fluid_heating_time: 10.0,
            hard_line_inner_diameter: 3.3e-3,
            hard_line_wall_thickness: 0.71e-3,
            hard_line_youngs_modulus: 2.07e11,
            hard_line_length: 1.5,
            hose_inner_diameter: 3.2e-3,
            hose_youngs_modulus: 5.0e9,
            hose_wall_thickness: 1.0e-3,
            hose_length: 0.4,
            fluid_density: 850.0,
            fluid_bulk_modulus: 1.7e9,
            fluid_kinematic_viscosity: 15e-6,
            caliper_dead_volume: 35e-6,
            caliper_piston_diameter: 66.7e-3,
            caliper_piston_mass: 0.75,
            seal_stiffness: 1.07e7,
            piston_damping: 1000.0,
            pad_clearance: 0.12e-3,
            caliper_layout: 0.0,
            pad_contact_stiffness: 3.4e7,
            pad_contact_damping: 1000.0,
            caliper_stiffness: 1.25e8,
            caliper_mass: 3.0,
            caliper_damping: 1000.0,
            pad_groove_friction: 12.0,
            guide_pin_friction: 8.0,
            presliding_displacement: 1e-6,
            pad_friction_coefficient: 0.38,
            effective_radius: 0.1,
            friction_faces: 2.0,
            other_wheels_compliance: 0.0,
            pressure_drive: 0.0,
            integrator: IntegratorParams::default(),
        }
    }
}

const fn info(
    name: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    description: &'static str,
) -> ParamInfo {
    ParamInfo {
        name,
        unit,
        min,
        max,
        description,
    }
}

/// Every settable real parameter, in declaration order (the FMU declares these).
static INFOS: &[ParamInfo] = &[
    info(
        "pedal_ratio",
        "1",
        1.0,
        20.0,
        "pedal travel / master-cylinder piston travel",
    ),
    info(
        "master_cylinder_diameter",
        "m",
        5e-3,
        0.1,
        "master-cylinder piston diameter (Table 1)",
    ),
    info(
        "master_cylinder_free_travel",
        "m",
        0.0,
        0.02,
        "master piston travel until the compensating port closes",
    ),
    info(
        "master_cylinder_dead_volume",
        "m3",
        1e-7,
        1e-3,
        "master-cylinder dead volume (Table 1)",
    ),
    info(
        "compensating_port_conductance",
        "m3/(s.Pa)",
        1e-14,
        1e-7,
        "conductance of the open compensating port / cup recuperation",
    ),
    info(
        "reservoir_pressure",
        "Pa",
        0.0,
        1e6,
        "gauge pressure of the reservoir (head)",
    ),
    info(
        "compensating_port_closed",
        "1",
        0.0,
        1.0,
        "1 = compensating port held closed (no pushrod free play), 0 = opens on release",
    ),
    info(
        "residual_valve_pressure",
        "Pa",
        0.0,
        1e6,
        "residual check valve setting above the reservoir head (drum ~48 kPa, disc 0)",
    ),
    info(
        "fluid_thermal_expansion",
        "1/K",
        0.0,
        1e-2,
        "cubical thermal expansion of the brake fluid",
    ),
    info(
        "fluid_temperature_rise",
        "K",
        0.0,
        200.0,
        "temperature rise of the caliper-side fluid during braking",
    ),
    info(
        "fluid_heating_time",
        "s",
        1e-3,
        1e4,
        "applied-pedal time over which the fluid temperature rise builds up",
    ),
    info(
        "hard_line_inner_diameter",
        "m",
        1e-3,
        0.02,
        "hard line inner diameter (Table 1)",
    ),
    info(
        "hard_line_wall_thickness",
        "m",
        1e-4,
        0.01,
        "hard line wall thickness (Table 1)",
    ),
    info(
        "hard_line_youngs_modulus",
        "Pa",
        1e9,
        1e12,
        "hard line Young's modulus (steel)",
    ),
    info("hard_line_length", "m", 0.0, 20.0, "hard line length"),
    info(
        "hose_inner_diameter",
        "m",
        1e-3,
        0.02,
        "hose inner diameter (Table 1)",
    ),
    info(
        "hose_youngs_modulus",
        "Pa",
        1e6,
        1e12,
        "hose wall Young's modulus (Table 1)",
    ),
    info(
        "hose_wall_thickness",
        "m",
        1e-4,
        0.02,
        "effective thin-wall hose wall thickness",
    ),
    info("hose_length", "m", 0.0, 10.0, "hose length"),
    info(
        "fluid_density",
        "kg/m3",
        500.0,
        2000.0,
        "brake-fluid density (Table 1)",
    ),
    info(
        "fluid_bulk_modulus",
        "Pa",
        1e8,
        1e10,
        "brake-fluid bulk modulus (Table 1)",
    ),
    info(
        "fluid_kinematic_viscosity",
        "m2/s",
        1e-7,
        1e-2,
        "brake-fluid kinematic viscosity (line resistance)",
    ),
    info(
        "caliper_dead_volume",
        "m3",
        1e-7,
        1e-3,
        "caliper dead volume (Table 1)",
    ),
    info(
        "caliper_piston_diameter",
        "m",
        0.01,
        0.2,
        "caliper piston diameter (Table 1)",
    ),
    info(
        "caliper_piston_mass",
        "kg",
        0.01,
        10.0,
        "caliper piston mass incl. inner pad (Table 1)",
    ),
    info(
        "seal_stiffness",
        "N/m",
        0.0,
        1e10,
        "internal seal spring stiffness K_c (Table 1)",
    ),
    info(
        "piston_damping",
        "N.s/m",
        0.0,
        1e6,
        "viscous damping of the piston in its bore",
    ),
    info(
        "pad_clearance",
        "m",
        0.0,
        0.005,
        "single-side pad/disc clearance, each side (Table 1)",
    ),
    info(
        "caliper_layout",
        "1",
        0.0,
        1.0,
        "caliper layout: 0 floating (gap each side), 1 lumped (one gap, paper's Amesim model)",
    ),
    info(
        "pad_contact_stiffness",
        "N/m",
        1e5,
        1e10,
        "pad contact stiffness K_p per pad (Table 1)",
    ),
    info(
        "pad_contact_damping",
        "N.s/m",
        0.0,
        1e6,
        "pad contact damping per pad",
    ),
    info(
        "caliper_stiffness",
        "N/m",
        1e5,
        1e11,
        "caliper stiffness K_t (Table 2, N/m)",
    ),
    info(
        "caliper_mass",
        "kg",
        0.1,
        50.0,
        "total caliper mass, two equal masses",
    ),
    info(
        "caliper_damping",
        "N.s/m",
        0.0,
        1e6,
        "damping across the caliper spring",
    ),
    info(
        "pad_groove_friction",
        "N",
        0.0,
        1e4,
        "pad-in-groove sliding resistance f_s per pad (Table 2)",
    ),
    info(
        "guide_pin_friction",
        "N",
        0.0,
        1e4,
        "guide-pin sliding resistance f_x (Table 2)",
    ),
    info(
        "presliding_displacement",
        "m",
        1e-9,
        1e-4,
        "elastic pre-sliding displacement of the sliding resistances",
    ),
    info(
        "pad_friction_coefficient",
        "1",
        0.0,
        2.0,
        "pad/disc friction coefficient mu (Table 2)",
    ),
    info(
        "effective_radius",
        "m",
        0.01,
        1.0,
        "effective braking radius R_e (Table 2)",
    ),
    info(
        "friction_faces",
        "1",
        1.0,
        2.0,
        "rubbing faces in the torque: 2 both pads, 1 eq. 1 literally",
    ),
    info(
        "other_wheels_compliance",
        "m3/Pa",
        0.0,
        1e-9,
        "lumped compliance of the other wheels on the master cylinder",
    ),
    info(
        "max_substep",
        "s",
        1e-7,
        1e-3,
        "largest internal implicit-Euler sub-step",
    ),
    info(
        "pressure_drive",
        "1",
        0.0,
        1.0,
        "0 = pedal_travel drives the master cylinder, 1 = its pressure follows pressure_demand",
    ),
];

impl HydraulicParams {
    /// Back pressure of the open compensating port [Pa]: the reservoir head plus a residual
    /// check valve's setting. The released caliper settles at it.
    pub fn port_back_pressure(&self) -> f64 {
        self.reservoir_pressure + self.residual_valve_pressure
    }

    /// Rest gap between the outer (finger-side) pad and the disc [m]: `pad_clearance` in the
    /// floating layout, 0 in the lumped one (its single gap is on the piston side).
    pub fn outer_clearance_at_rest(&self) -> f64 {
        if self.caliper_layout >= 0.5 {
            0.0
        } else {
            self.pad_clearance
        }
    }

    /// Every settable real parameter, in declaration order.
    pub fn infos() -> &'static [ParamInfo] {
        INFOS
    }

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "pedal_ratio" => &mut self.pedal_ratio,
            "master_cylinder_diameter" => &mut self.master_cylinder_diameter,
            "master_cylinder_free_travel" => &mut self.master_cylinder_free_travel,
            "master_cylinder_dead_volume" => &mut self.master_cylinder_dead_volume,
            "compensating_port_conductance" => &mut self.compensating_port_conductance,
            "reservoir_pressure" => &mut self.reservoir_pressure,
            "compensating_port_closed" => &mut self.compensating_port_closed,
            "residual_valve_pressure" => &mut self.residual_valve_pressure,
            "fluid_thermal_expansion" => &mut self.fluid_thermal_expansion,
            "fluid_temperature_rise" => &mut self.fluid_temperature_rise,
            "fluid_heating_time" => &mut self.fluid_heating_time,
            "hard_line_inner_diameter" => &mut self.hard_line_inner_diameter,
            "hard_line_wall_thickness" => &mut self.hard_line_wall_thickness,
            "hard_line_youngs_modulus" => &mut self.hard_line_youngs_modulus,
            "hard_line_length" => &mut self.hard_line_length,
            "hose_inner_diameter" => &mut self.hose_inner_diameter,
            "hose_youngs_modulus" => &mut self.hose_youngs_modulus,
            "hose_wall_thickness" => &mut self.hose_wall_thickness,
            "hose_length" => &mut self.hose_length,
            "fluid_density" => &mut self.fluid_density,
            "fluid_bulk_modulus" => &mut self.fluid_bulk_modulus,
            "fluid_kinematic_viscosity" => &mut self.fluid_kinematic_viscosity,
            "caliper_dead_volume" => &mut self.caliper_dead_volume,
            "caliper_piston_diameter" => &mut self.caliper_piston_diameter,
            "caliper_piston_mass" => &mut self.caliper_piston_mass,
            "seal_stiffness" => &mut self.seal_stiffness,
            "piston_damping" => &mut self.piston_damping,
            "pad_clearance" => &mut self.pad_clearance,
            "caliper_layout" => &mut self.caliper_layout,
            "pad_contact_stiffness" => &mut self.pad_contact_stiffness,
            "pad_contact_damping" => &mut self.pad_contact_damping,
            "caliper_stiffness" => &mut self.caliper_stiffness,
            "caliper_mass" => &mut self.caliper_mass,
            "caliper_damping" => &mut self.caliper_damping,
            "pad_groove_friction" => &mut self.pad_groove_friction,
            "guide_pin_friction" => &mut self.guide_pin_friction,
            "presliding_displacement" => &mut self.presliding_displacement,
            "pad_friction_coefficient" => &mut self.pad_friction_coefficient,
            "effective_radius" => &mut self.effective_radius,
            "friction_faces" => &mut self.friction_faces,
            "other_wheels_compliance" => &mut self.other_wheels_compliance,
            "max_substep" => &mut self.integrator.max_substep_s,
            "pressure_drive" => &mut self.pressure_drive,
            _ => return None,
        })
    }

    /// Set one real parameter by name, checking its range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), HydraulicError> {
        let info = INFOS
            .iter()
            .find(|i| i.name == name)
            .ok_or_else(|| HydraulicError(format!("unknown parameter {name}={value}")))?;
        if !value.is_finite() || value < info.min || value > info.max {
            return Err(HydraulicError(format!(
                "parameter {name}={value} outside [{}, {}] {}",
                info.min, info.max, info.unit
            )));
        }
        match self.slot(name) {
            Some(slot) => {
                *slot = value;
                Ok(())
            }
            None => Err(HydraulicError(format!("unknown parameter {name}={value}"))),
        }
    }

    /// Get one real parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        // `slot` needs `&mut`; a clone of this small struct keeps one name table.
        let mut copy = self.clone();
        copy.slot(name).map(|v| *v)
    }

    /// Check every real parameter against its range and the integrator settings.
    pub fn validate(&self) -> Result<(), HydraulicError> {
        for info in INFOS {
            let v = self
                .get(info.name)
                .ok_or_else(|| HydraulicError(format!("parameter {} has no field", info.name)))?;
            if !v.is_finite() || v < info.min || v > info.max {
                return Err(HydraulicError(format!(
                    "parameter {}={v} outside [{}, {}] {}",
                    info.name, info.min, info.max, info.unit
                )));
            }
        }
        let ip = &self.integrator;
        if ip.max_newton_iterations == 0 || ip.max_newton_iterations > 200 {
            return Err(HydraulicError(
                "max_newton_iterations must be 1..=200".into(),
            ));
        }
        if ip.max_halvings > 30 {
            return Err(HydraulicError("max_halvings must be <= 30".into()));
        }
        if !(ip.rel_tolerance > 0.0 && ip.rel_tolerance < 1e-3) {
            return Err(HydraulicError("rel_tolerance must be in (0, 1e-3)".into()));
        }
        if self.compensating_port_closed != 0.0 && self.compensating_port_closed != 1.0 {
            return Err(HydraulicError(
                "compensating_port_closed must be 0 or 1".into(),
            ));
        }
        if self.caliper_layout != 0.0 && self.caliper_layout != 1.0 {
            return Err(HydraulicError(
                "caliper_layout must be 0 (floating) or 1 (lumped)".into(),
            ));
        }
        if self.pressure_drive != 0.0 && self.pressure_drive != 1.0 {
            return Err(HydraulicError(
                "pressure_drive must be 0 (pedal) or 1 (pressure)".into(),
            ));
        }
        if self.friction_faces != 1.0 && self.friction_faces != 2.0 {
            return Err(HydraulicError("friction_faces must be 1 or 2".into()));
        }
        Ok(())
    }
}
