//! Parameters of the seal contact: paper Table 3 plus the documented choices for what the
//! paper omits (table with sources in `docs/physics.md`). Every parameter is reachable by name
//! through [`SealParams::set`]/[`SealParams::get`] as an `f64` (integers and enums encoded
//! as whole numbers), so the FMU can expose all of them.

use serde::{Deserialize, Serialize};

use super::{ParamError, ParamInfo, SolverKind};

macro_rules! seal_params {
    ($( $(#[$doc:meta])* $name:ident : $default:expr, $unit:expr, $min:expr, $max:expr, $desc:expr, $int:expr; )*) => {
        /// Parameters of the seal contact. Defaults: paper Table 3 plus the documented choices
        /// for what the paper omits (see `docs/physics.md`). All values SI except temperatures
        /// (°C, names end in `_c`). Integer/enum parameters are stored as whole `f64` numbers.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(default)]
        pub struct SealParams {
            $( $(#[$doc])* pub $name: f64, )*
        }

        impl Default for SealParams {
            fn default() -> Self {
                Self { $( $name: $default, )* }
            }
        }

        const INFOS: &[ParamInfo] = &[
            $( ParamInfo { name: stringify!($name), unit: $unit, min: $min, max: $max, description: $desc }, )*
        ];
        const INTEGER: &[bool] = &[ $( $int, )* ];

        impl SealParams {
            fn slot_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $( stringify!($name) => Some(&mut self.$name), )*
                    _ => None,
                }
            }
            fn slot(&self, name: &str) -> Option<f64> {
                match name {
                    $( stringify!($name) => Some(self.$name), )*
                    _ => None,
                }
            }
        }
    };
}

seal_params! {
    // --- geometry (Table 3, eqs. 19, 21, 33–34) ---
    /// Piston outer diameter D_rod [m] (Table 3).
    piston_diameter_m: 0.050, "m", 1e-3, 1.0, "piston outer diameter D_rod (Table 3)", false;
    /// Piston inner (bore) diameter d_rod [m] of eq. 21 (Table 3 "rod diameter").
    piston_inner_diameter_m: 0.047, "m", 0.0, 1.0, "piston inner diameter d_rod, eq. 21 (Table 3)", false;
    /// Cylinder inner diameter (groove bottom) [m]; radial seal section = (this − D)/2.
    cylinder_inner_diameter_m: 0.060, "m", 1e-3, 1.0, "cylinder inner diameter; radial seal section = (D_cyl - D)/2 (Table 3)", false;
    /// Axial seal width W [m] (Table 3).
    seal_width_m: 0.0035, "m", 1e-4, 0.1, "seal axial width W (Table 3)", false;
    /// Installation squeeze s [-]: radial interference ΔR of the seal section in its groove
    /// over the groove's radial section, s = ΔR/h_groove (Table 3's 0.2 mm on 5 mm = 0.04),
    /// so eq. 19's ε_z = −s. Default 0.20: the paper's own restoring force (58–63 N at p ≤ 0,
    /// §5.2 text of Fig. 18) identified through eq. 19 (docs/assessment.md, "Seal
    /// installation"); the upper end of dynamic-seal practice (10–20 %, Parker O-Ring Handbook
    /// ORD 5700). Not from Table 6.
    seal_squeeze: 0.20, "1", 0.0, 0.5, "installation squeeze s = interference/radial section, eq. 19 eps_z = -s; default 0.20 identified from the paper's restoring force 58-63 N at p<=0 (Sec. 5.2), upper end of practice 10-20 % (Parker ORD 5700)", false;
    /// Circumferential installation stretch ε_y of eq. 19 [-] (assumed).
    seal_circumferential_strain: 0.01, "1", -0.1, 0.2, "circumferential stretch eps_y of eq. 19 (assumed)", false;
    /// Chamfer radius r of eq. 34 [m]; also the length over which p_sc falls at each edge.
    seal_chamfer_radius_m: 0.0003, "m", 1e-6, 0.01, "seal edge chamfer radius r (eq. 34) = edge fall-off length of p_sc", false;
    /// Tilt τ of the static contact pressure: p_sc ∝ 1 + τ(2y/W_c − 1) (fluid side higher).
    contact_pressure_tilt: 0.3, "1", -0.9, 0.9, "linear tilt of p_sc(y), > 0 = higher on the fluid side", false;
    // --- materials (Table 3) ---
    /// Piston/cylinder Young's modulus [Pa] (Table 3: 2.07e5 MPa).
    piston_youngs_modulus_pa: 2.07e11, "Pa", 1e9, 1e13, "piston/cylinder Young's modulus (Table 3)", false;
    /// Piston/cylinder Poisson ratio (Table 3).
    piston_poisson_ratio: 0.3, "1", 0.0, 0.499, "piston/cylinder Poisson ratio (Table 3)", false;
    /// Piston thermal expansion [1/K] (Table 3).
    piston_thermal_expansion_per_k: 12e-6, "1/K", 0.0, 1e-3, "piston thermal expansion coefficient (Table 3)", false;
    /// Seal thermal expansion [1/K] (Table 3).
    seal_thermal_expansion_per_k: 2e-4, "1/K", 0.0, 1e-2, "seal thermal expansion coefficient (Table 3)", false;
    /// Seal Poisson ratio (Table 3).
    seal_poisson_ratio: 0.49, "1", 0.0, 0.4999, "seal Poisson ratio (Table 3)", false;
    /// Factor on the seal modulus E(T) = 7.1717 − 0.01364·T MPa (§3, 23–135 °C).
    seal_modulus_factor: 1.0, "1", 0.1, 10.0, "factor on E(T) = 7.1717 - 0.01364 T MPa (sensitivity)", false;
    /// Installation / reference temperature θ0 [°C] of eqs. 19, 21, 34.
    reference_temperature_c: 23.0, "degC", -40.0, 135.0, "installation (reference) temperature theta_0", false;
    // --- roughness and asperities (Table 3, eqs. 6–11) ---
    /// Seal RMS roughness σ1 [m] (Table 3).
    seal_roughness_m: 1.67e-6, "m", 1e-9, 1e-4, "seal RMS roughness sigma_1 (Table 3)", false;
    /// Piston RMS roughness σ2 [m] (Table 3).
    piston_roughness_m: 0.23e-6, "m", 0.0, 1e-4, "piston RMS roughness sigma_2 (Table 3)", false;
    /// Asperity summit radius R (β) [m] (assumed, see docs).
    asperity_radius_m: 10e-6, "m", 1e-8, 1e-2, "asperity summit radius R (assumed)", false;
    /// GW product η·β·σ (asperity density × radius × composite roughness) [-].
    asperity_density_radius_roughness: 0.05, "1", 1e-4, 1.0, "GW eta*beta*sigma (assumed, 0.03-0.05 typical)", false;
    /// Amplitude of a seeded node-level realisation of the roughness heights in eq. 6, as a
    /// fraction of σ1, σ2 (0 = GW average only; see docs for why 0 is the default).
    roughness_realisation_scale: 0.0, "1", 0.0, 3.0, "node-level roughness realisation amplitude / sigma (eq. 6), 0 = off", false;
    /// Seed of the roughness realisation (integer).
    roughness_seed: 1.0, "1", 0.0, 4294967295.0, "seed of the roughness realisation (integer)", true;
    // --- friction and wear (Table 3, eqs. 25–27, 32) ---
    /// Dry (asperity) friction coefficient f_c (Table 3: 0.06).
    dry_friction_coefficient: 0.06, "1", 0.0, 1.0, "dry friction coefficient f_c (Table 3)", false;
    /// Dry wear coefficient k0 of eq. 26 [-] (assumed).
    wear_coefficient: 1e-5, "1", 0.0, 1.0, "Archard dry wear coefficient k_0, eq. 26 (assumed)", false;
    /// Seal surface hardness H_m of eq. 25 [Pa] (assumed).
    seal_hardness_pa: 1e7, "Pa", 1e5, 1e10, "seal surface hardness H_m, eq. 25 (assumed)", false;
    // --- brake fluid ---
    /// Fluid density at zero gauge pressure [kg/m³] (Table 3).
    fluid_density_kg_per_m3: 850.0, "kg/m3", 100.0, 3000.0, "brake fluid density (Table 3)", false;
    /// Fluid bulk modulus [Pa] (Table 3): c_a = 1/K of the Dowson–Higginson density.
    fluid_bulk_modulus_pa: 1.7e9, "Pa", 1e7, 1e18, "brake fluid bulk modulus (Table 3); Dowson-Higginson c_a = 1/K", false;
    /// Dowson–Higginson c_b [1/Pa] (standard 1.7e-9).
    fluid_density_cb_per_pa: 1.7e-9, "1/Pa", 0.0, 1e-6, "Dowson-Higginson density constant c_b (standard value)", false;
    /// Kinematic viscosity at −40 °C [m²/s] (FMVSS 116 DOT 4 limit 1800 mm²/s; typical 1500).
    fluid_viscosity_m40_m2_per_s: 1.5e-3, "m2/s", 1e-6, 1e-1, "kinematic viscosity at -40 degC (DOT 4, FMVSS 116)", false;
    /// Kinematic viscosity at 100 °C [m²/s] (FMVSS 116 DOT 4: ≥ 1.5 mm²/s; typical 2).
    fluid_viscosity_100_m2_per_s: 2.0e-6, "m2/s", 1e-7, 1e-3, "kinematic viscosity at 100 degC (DOT 4, FMVSS 116)", false;
    /// Factor on the viscosity (sensitivity studies).
    fluid_viscosity_factor: 1.0, "1", 0.01, 100.0, "factor on the fluid viscosity (sensitivity)", false;
    /// Pressure–viscosity coefficient α of η = η0·exp(α p) [1/Pa] (assumed ~1e-8).
    pressure_viscosity_coefficient_per_pa: 1e-8, "1/Pa", 0.0, 1e-7, "pressure-viscosity coefficient alpha (assumed)", false;
    /// Cavitation pressure (gauge) [Pa]: Reynolds pressures below it are clipped to it.
    cavitation_pressure_pa: -101325.0, "Pa", -1e12, 0.0, "cavitation (gauge) pressure of the film (Christopherson); very negative = off", false;
    // --- stick/slip (§5.2) ---
    /// Axial shear stiffness k_t of the seal [N/m]; 0 = derive G(T)·π·D·W/section.
    seal_shear_stiffness_n_per_m: 0.0, "N/m", 0.0, 1e10, "seal axial shear stiffness k_t; 0 = G(T)*pi*D*W/section", false;
    // --- solver ---
    /// Circumferential cells (integer).
    grid_nx: 40.0, "1", 1.0, 2048.0, "circumferential grid cells (integer, paper 40)", true;
    /// Axial cells (integer).
    grid_ny: 20.0, "1", 2.0, 2048.0, "axial grid cells (integer, paper 20)", true;
    /// Solver: 0 = fast, 1 = reference SOR (the paper's scheme).
    solver: 0.0, "1", 0.0, 1.0, "coupled solver: 0 = fast, 1 = reference point SOR", true;
    /// Film convergence tolerance ε_h (max film change / σ) (paper 1e-4).
    tolerance: 1e-4, "1", 1e-12, 0.1, "film convergence tolerance eps_h (max change / sigma; paper 1e-4)", false;
    /// Cap of the coupled (outer) iterations (integer).
    max_iterations: 300.0, "1", 1.0, 1e6, "maximum coupled (outer) iterations (integer)", true;
    /// SOR factor β_h of the Reynolds point sweeps (paper 1.59).
    reynolds_sor_factor: 1.59, "1", 0.05, 1.99, "SOR factor of the Reynolds sweeps (paper beta_h = 1.59)", false;
    /// Relative tolerance of the linear Reynolds / deflection solves.
    linear_tolerance: 1e-9, "1", 1e-15, 1e-2, "relative tolerance of the linear (SOR) solves", false;
    /// Cap of SOR sweeps per linear solve (integer).
    linear_max_sweeps: 200000.0, "1", 1.0, 1e8, "maximum SOR sweeps per linear solve (integer)", true;
    /// Damping of the film (deflection) update, eq. 36 (1 = full damped-Newton step).
    film_relaxation: 1.0, "1", 0.01, 1.0, "relaxation of the film update (eq. 36), <= 1", false;
    /// Floor of the Reynolds flow gap as a fraction of σ (numerical guard, see docs).
    film_gap_floor_ratio: 0.01, "1", 1e-6, 1.0, "floor of the Reynolds flow gap / sigma (numerical guard)", false;
    // --- groove roll-back chamfer (issue 12; Anwana, Cai & Chang, SAE 2002-01-0927) ---
    // Appended, not placed beside the stick/slip block, so that the value references of the
    // parameters above (vr 100 + index) stay what hosts have stored.
    /// Axial width w of the groove's roll-back chamfer at the bore [m]; 0 = square groove.
    /// Default 0.4 mm: assumed, of the order of the caliper grooves in the SAE papers above
    /// (the source paper gives no groove geometry).
    groove_chamfer_width_m: 0.0004, "m", 0.0, 0.005, "axial width w of the groove roll-back chamfer at the bore; 0 = square groove (assumed 0.4 mm, SAE 2002-01-0927)", false;
    /// Angle θ of the chamfer to the bore axis [deg] (assumed 20°, as above).
    groove_chamfer_angle_deg: 20.0, "deg", 1.0, 89.0, "angle of the groove roll-back chamfer to the bore axis (assumed 20 deg, SAE 2002-01-0927)", false;
}

impl SealParams {
    /// Every settable parameter, in declaration order.
    pub fn infos() -> &'static [ParamInfo] {
        INFOS
    }

    fn info(name: &str) -> Option<(usize, &'static ParamInfo)> {
        INFOS.iter().enumerate().find(|(_, i)| i.name == name)
    }

    /// Set one parameter by name, checking its range (and integrality).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let Some((k, info)) = Self::info(name) else {
            return Err(ParamError(format!("unknown seal parameter `{name}`")));
        };
        check_one(info, INTEGER[k], value)?;
        if let Some(slot) = self.slot_mut(name) {
            *slot = value;
        }
        Ok(())
    }

    /// Get one parameter by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.slot(name)
    }

    /// Check every parameter and their consistency.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (k, info) in INFOS.iter().enumerate() {
            let v = self.slot(info.name).unwrap_or(f64::NAN);
            check_one(info, INTEGER[k], v)?;
        }
        if self.piston_inner_diameter_m >= self.piston_diameter_m {
            return Err(ParamError(format!(
                "piston_inner_diameter_m={} must be < piston_diameter_m={}",
                self.piston_inner_diameter_m, self.piston_diameter_m
            )));
        }
        if self.cylinder_inner_diameter_m <= self.piston_diameter_m {
            return Err(ParamError(format!(
                "cylinder_inner_diameter_m={} must be > piston_diameter_m={}",
                self.cylinder_inner_diameter_m, self.piston_diameter_m
            )));
        }
        if 2.0 * self.seal_chamfer_radius_m >= self.seal_width_m {
            return Err(ParamError(format!(
                "seal_chamfer_radius_m={} must be < seal_width_m/2={}",
                self.seal_chamfer_radius_m,
                self.seal_width_m / 2.0
            )));
        }
        if self.fluid_viscosity_100_m2_per_s >= self.fluid_viscosity_m40_m2_per_s {
            return Err(ParamError(format!(
                "fluid_viscosity_100_m2_per_s={} must be < fluid_viscosity_m40_m2_per_s={}",
                self.fluid_viscosity_100_m2_per_s, self.fluid_viscosity_m40_m2_per_s
            )));
        }
        Ok(())
    }

    /// Radial section of the seal groove [m] = (D_cyl − D)/2.
    pub fn radial_section_m(&self) -> f64 {
        0.5 * (self.cylinder_inner_diameter_m - self.piston_diameter_m)
    }
    /// Free (uninstalled) radial section of the seal [m]: h_groove·(1 + s), the installed
    /// radial interference being ΔR = s·h_groove.
    pub fn free_radial_section_m(&self) -> f64 {
        self.radial_section_m() * (1.0 + self.seal_squeeze)
    }
    /// Composite RMS roughness σ = sqrt(σ1² + σ2²) [m] (eq. 10).
    pub fn composite_roughness_m(&self) -> f64 {
        self.seal_roughness_m.hypot(self.piston_roughness_m)
    }
    /// Circumferential grid cells.
    pub fn nx(&self) -> usize {
        self.grid_nx as usize
    }
    /// Axial grid cells.
    pub fn ny(&self) -> usize {
        self.grid_ny as usize
    }
    /// The selected coupled solver.
    pub fn solver_kind(&self) -> SolverKind {
        if self.solver >= 0.5 {
            SolverKind::ReferenceSor
        } else {
            SolverKind::Fast
        }
    }
    /// Select the coupled solver.
    pub fn set_solver_kind(&mut self, kind: SolverKind) {
        self.solver = match kind {
            SolverKind::Fast => 0.0,
            SolverKind::ReferenceSor => 1.0,
        };
    }
}

fn check_one(info: &ParamInfo, integer: bool, v: f64) -> Result<(), ParamError> {
    if !v.is_finite() || v < info.min || v > info.max {
        return Err(ParamError(format!(
            "seal parameter `{}` = {v} out of range [{}, {}] {} ({})",
            info.name, info.min, info.max, info.unit, info.description
        )));
    }
    if integer && v.fract() != 0.0 {
        return Err(ParamError(format!(
            "seal parameter `{}` = {v} must be a whole number in [{}, {}]",
            info.name, info.min, info.max
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_every_info_is_gettable() {
        let p = SealParams::default();
        p.validate().unwrap();
        for i in SealParams::infos() {
            let v = p.get(i.name).unwrap();
            assert!(v >= i.min && v <= i.max, "{}", i.name);
            let mut q = p.clone();
            q.set(i.name, v).unwrap();
        }
    }

    #[test]
    fn errors_name_parameter_and_range() {
        let mut p = SealParams::default();
        let e = p.set("dry_friction_coefficient", 2.0).unwrap_err();
        assert!(
            e.0.contains("dry_friction_coefficient") && e.0.contains("[0, 1]"),
            "{e}"
        );
        assert!(p.set("no_such", 1.0).unwrap_err().0.contains("no_such"));
        assert!(p.set("grid_nx", 10.5).is_err());
        assert!(p.set("tolerance", f64::NAN).is_err());
    }
}
