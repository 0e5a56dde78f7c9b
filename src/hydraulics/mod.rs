//! The reference hydraulic brake model (paper §2.1, Fig. 1, Table 1): pedal -> master
//! cylinder -> hard line and hose -> caliper piston -> pads -> braking and drag torque.
//! Plain Rust; integrates its own stiff ODE inside each communication step.
//!
//! Sign convention: piston displacement and velocity > 0 towards the disc (extension), measured
//! relative to the caliper bore (what the seal in its groove sees); `seal_force_n` is the force
//! of the seal on the piston, > 0 towards the disc. SI units everywhere; pressures are gauge.
//!
//! Layout: [`params`] (parameters and their ranges), `model` (the physics: residual of one
//! implicit-Euler sub-step), solved by [`crate::numerics::dense_newton`] (Newton on a 6-vector,
//! no heap). The model and its choices are described in `docs/hydraulics.md`.

use serde::{Deserialize, Serialize};

pub use crate::seal::ParamInfo;

pub mod model;
pub mod params;
pub use params::{HydraulicParams, IntegratorParams};

use crate::numerics::dense_newton::{NewtonParams, newton};
use model::{Derived, MasterDrive, State, SubStep, Unknowns};

#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicError(pub String);

impl std::fmt::Display for HydraulicError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for HydraulicError {}

/// Inputs held over one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HydraulicInput {
    /// Brake pedal travel \[m\].
    pub pedal_travel_m: f64,
    /// Force of the seal on the caliper piston \[N\], > 0 towards the disc.
    pub seal_force_n: f64,
    /// Pushrod pressure demand \[Pa\], gauge: the master-cylinder pressure to follow when
    /// `pressure_drive` = 1 (then the pedal travel is not used); unused otherwise.
    #[serde(default)]
    pub pressure_demand_pa: f64,
}

/// Outputs at the end of a communication step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HydraulicOutput {
    /// Caliper piston velocity relative to its bore [m/s], > 0 towards the disc.
    pub piston_velocity_mps: f64,
    /// Caliper piston displacement relative to its bore from the rest position \[m\].
    pub piston_displacement_m: f64,
    /// Caliper (seal) pressure \[Pa\], gauge.
    pub caliper_pressure_pa: f64,
    /// Single-side (inner, piston side) pad/disc clearance \[m\]; negative = pad compressed
    /// against the disc.
    pub brake_clearance_m: f64,
    /// Inner pad contact force (piston side) \[N\].
    pub pad_contact_force_n: f64,
    /// Braking torque, eq. 1 per rubbing face: `friction_faces · μ · R_e · (F_in + F_out)/2` [N·m].
    pub braking_torque_nm: f64,
    /// Residual drag torque [N·m]: while released, eq. 1 on the residual pad contact forces
    /// of the dynamic model, `friction_faces · μ · R_e · (F_in + F_out)/2` (these forces
    /// already contain eq. 2's sliding resistances through the force balance); 0 while applied.
    pub drag_torque_nm: f64,
    /// Eq. 2 read literally [N·m]: while released, `friction_faces · μ · R_e · ((F_in + F_out)/2
    /// + (f_s + f_x) · [a pad touches the disc])`; an upper bound of `drag_torque_nm`.
    pub drag_torque_eq2_nm: f64,
    /// Residual caliper pressure \[Pa\]: the caliper pressure while released, 0 while applied.
    pub residual_pressure_pa: f64,
    /// Outer pad (finger side) pad/disc clearance \[m\]; negative = compressed.
    pub outer_clearance_m: f64,
    /// Double-sided clearance: inner + outer clearance \[m\] (Table 6 column).
    pub brake_clearance_double_m: f64,
    /// Outer pad contact force \[N\].
    pub outer_pad_contact_force_n: f64,
    /// Master-cylinder chamber pressure \[Pa\], gauge.
    pub master_pressure_pa: f64,
    /// Master-cylinder piston travel \[m\] (pedal travel / pedal ratio).
    pub master_piston_travel_m: f64,
    /// Seal force acting on the piston \[N\] (the input, or the internal spring).
    pub seal_force_n: f64,
    /// Caliper housing displacement \[m\] (floating caliper, > 0 towards the disc).
    pub caliper_displacement_m: f64,
    /// The pedal is released: the master piston is behind its compensating port.
    pub released: bool,
}

/// Fluid volume bookkeeping since construction \[m³\] (the conservation check).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VolumeBalance {
    /// Volume swept by the master-cylinder piston.
    pub master_swept: f64,
    /// Volume that entered the master chamber from the reservoir (negative: returned).
    pub reservoir_inflow: f64,
    /// Volume swept by the caliper piston in its bore.
    pub caliper_piston: f64,
    /// Fluid compression in node M and node C.
    pub fluid_compression: f64,
    /// Hard line and hose wall expansion.
    pub line_expansion: f64,
    /// Other wheels' lumped consumption.
    pub other_wheels: f64,
    /// Thermal expansion of the caliper-side fluid (a source).
    pub thermal_expansion: f64,
}

impl VolumeBalance {
    /// `master_swept + reservoir_inflow - (everything stored)`: zero up to solver tolerance.
    pub fn error(&self) -> f64 {
        self.master_swept + self.reservoir_inflow + self.thermal_expansion
            - (self.caliper_piston
                + self.fluid_compression
                + self.line_expansion
                + self.other_wheels)
    }
}

/// The brake hydraulic model: state, parameters and the last output (FMU state: serialisable).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BrakeHydraulics {
    params: HydraulicParams,
    derived: Derived,
    state: State,
    initial: State,
    /// Pedal travel at the end of the last step [m]; the pedal is ramped linearly from it to
    /// the new input over the next step.
    pedal_m: f64,
    /// Pressure demand at the end of the last step [Pa], ramped the same way (pressure drive).
    #[serde(default)]
    demand_pa: f64,
    last: HydraulicOutput,
}

/// Sub-steps of at most `hmax` in a step `h_s`. A step a rounding error above a multiple of
/// hmax (a master's t[n+1] - t[n]) takes that many sub-steps, not one more: a host's step
/// then gives the same sub-steps as the exact one.
fn substeps(h_s: f64, hmax: f64) -> f64 {
    (h_s / hmax * (1.0 - 1e-12)).ceil().max(1.0)
}

impl BrakeHydraulics {
    pub fn new(params: HydraulicParams) -> Result<Self, HydraulicError> {
        params.validate()?;
        let derived = Derived::new(&params);
        let state = State::at_rest(&params);
        let mut me = Self {
            params,
            derived,
            state,
            initial: state,
            pedal_m: 0.0,
            demand_pa: 0.0,
            last: HydraulicOutput::default(),
        };
        me.last = me.compute_output(0.0);
        Ok(me)
    }
    pub fn params(&self) -> &HydraulicParams {
        &self.params
    }
    /// The internal state (for diagnostics and tests).
    pub fn state(&self) -> &State {
        &self.state
    }
    /// Lumped constants derived from the parameters.
    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    /// Integrate from `t_s` to `t_s + h_s` with the seal force held and the pedal (under
    /// pressure drive: the pressure demand) ramped linearly from the previous input to the
    /// new one. On error the state is unchanged.
    pub fn step(
        &mut self,
        input: &HydraulicInput,
        t_s: f64,
        h_s: f64,
    ) -> Result<HydraulicOutput, HydraulicError> {
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(HydraulicError(format!("step size h={h_s} must be > 0")));
        }
        if !input.pedal_travel_m.is_finite()
            || !input.seal_force_n.is_finite()
            || !input.pressure_demand_pa.is_finite()
        {
            return Err(HydraulicError(format!(
                "non-finite input at t={t_s}: pedal={} seal_force={} pressure_demand={}",
                input.pedal_travel_m, input.seal_force_n, input.pressure_demand_pa
            )));
        }
        let hmax = self.params.max_substep;
        if substeps(h_s, hmax) > 1e7 {
            return Err(HydraulicError(format!(
                "step h={h_s} s needs more than 1e7 sub-steps of {hmax} s"
            )));
        }
        let by_pressure = self.params.pressure_drive >= 0.5;
        // The driving value ramped over the step: pedal travel, or the pressure demand.
        let (p0, p1) = if by_pressure {
            (self.demand_pa, input.pressure_demand_pa)
        } else {
            (self.pedal_m, input.pedal_travel_m)
        };
        // The drive at fraction f of the step; both are >= 0: neither a pedal nor a pushrod
        // pulls the piston.
        let ratio = if by_pressure {
            1.0
        } else {
            self.params.pedal_ratio
        };
        let drive = |f: f64| (p0 + (p1 - p0) * f).max(0.0) / ratio;
        let seal = input.seal_force_n;
        // Step doubling costs three solves a try: below four fixed sub-steps it cannot win.
        let tol = self.params.substep_tolerance;
        let state = if tol > 0.0 && h_s >= 4.0 * hmax {
            self.controlled_substeps(&drive, h_s, seal, tol)
        } else {
            self.fixed_substeps(&drive, h_s, seal)
        }
        .map_err(|(f, e)| HydraulicError(format!("t={:.6} s: {}", t_s + h_s * f, e.0)))?;
        self.state = state;
        self.pedal_m = input.pedal_travel_m;
        self.demand_pa = input.pressure_demand_pa;
        self.last = self.compute_output(input.seal_force_n);
        Ok(self.last)
    }

    /// `ceil(h_s / max_substep)` equal sub-steps; an error carries the fraction of the step
    /// at which it arose.
    fn fixed_substeps(
        &self,
        drive: &dyn Fn(f64) -> f64,
        h_s: f64,
        seal: f64,
    ) -> Result<State, (f64, HydraulicError)> {
        let n = substeps(h_s, self.params.max_substep) as usize;
        let mut state = self.state;
        for k in 0..n {
            let (fa, fb) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            state = self
                .substep(&state, drive(fa), drive(fb), h_s / n as f64, seal, 0)
                .map_err(|e| (fa, e))?;
        }
        Ok(state)
    }

    /// Sub-steps from `max_substep` up to the whole step, each as long as step doubling
    /// allows: a sub-step of h is taken once whole and once as two halves, and the halves are
    /// kept when their difference, as a displacement, is within `tol` [m].
    fn controlled_substeps(
        &self,
        drive: &dyn Fn(f64) -> f64,
        h_s: f64,
        seal: f64,
        tol: f64,
    ) -> Result<State, (f64, HydraulicError)> {
        let hmin = self.params.max_substep;
        let mut state = self.state;
        let (mut t, mut h) = (0.0, h_s);
        while t < h_s {
            let rest = h_s - t;
            let last = h >= rest * (1.0 - 1e-9);
            let ht = if last { rest } else { h };
            let (fa, fb) = (t / h_s, if last { 1.0 } else { (t + ht) / h_s });
            if ht <= hmin * (1.0 + 1e-9) {
                state = self
                    .substep(&state, drive(fa), drive(fb), ht, seal, 0)
                    .map_err(|e| (fa, e))?;
                t = if last { h_s } else { t + ht };
                h = 2.0 * hmin;
                continue;
            }
            let fm = 0.5 * (fa + fb);
            let whole = self.substep(&state, drive(fa), drive(fb), ht, seal, 0);
            let halves = self
                .substep(&state, drive(fa), drive(fm), 0.5 * ht, seal, 0)
                .and_then(|m| self.substep(&m, drive(fm), drive(fb), 0.5 * ht, seal, 0));
            let err = match (&whole, &halves) {
                (Ok(w), Ok(hv)) => self.doubling_error(w, hv, ht, tol),
                _ => f64::INFINITY,
            };
            if err <= 1.0 {
                state = halves.map_err(|e| (fa, e))?;
                t = if last { h_s } else { t + ht };
                h = ht * (0.9 / err.sqrt()).min(2.0);
            } else {
                h = (ht * (0.9 / err.sqrt()).max(0.2)).max(hmin);
            }
        }
        Ok(state)
    }

    /// The largest difference between two results of one sub-step of length `h`, each
    /// counted as the displacement it amounts to, over `tol` [m]: positions and pre-sliding
    /// deflections as they are, a node pressure through the node's compliance over the caliper
    /// piston's area, the line flow's volume over h on that area. Velocities are left out:
    /// they are the fast modes implicit Euler damps (docs/hydraulics.md), and what the answers
    /// read (gaps, pad forces, pressures) is counted already.
    fn doubling_error(&self, a: &State, b: &State, h: f64, tol: f64) -> f64 {
        let d = &self.derived;
        let per_pa_m = d.compliance_caliper / d.area_caliper;
        let per_pa_master_m = d.compliance_master / d.area_caliper;
        [
            a.x_p - b.x_p,
            a.x_1 - b.x_1,
            a.x_2 - b.x_2,
            a.s_m - b.s_m,
            a.z_in - b.z_in,
            a.z_pin - b.z_pin,
            a.z_out - b.z_out,
            (a.p_c - b.p_c) * per_pa_m,
            (a.p_m - b.p_m) * per_pa_master_m,
            (a.q - b.q) * h / d.area_caliper,
        ]
        .iter()
        .fold(0.0_f64, |m, e| m.max(e.abs()))
            / tol
    }

    /// One implicit-Euler sub-step with the drive going from `sa` to `sb` (master travel
    /// [m], or under pressure drive the pressure demand [Pa]); halves itself on Newton
    /// failure up to `max_halvings` times (bounded work).
    fn substep(
        &self,
        s0: &State,
        sa: f64,
        sb: f64,
        h: f64,
        seal: f64,
        depth: usize,
    ) -> Result<State, HydraulicError> {
        let p = &self.params;
        let d = &self.derived;
        let drive = if p.pressure_drive >= 0.5 {
            MasterDrive::Pressure(sb)
        } else {
            MasterDrive::Travel(sb)
        };
        let st = SubStep {
            h,
            drive,
            seal_input_n: seal,
        };
        let np = NewtonParams {
            max_iterations: p.integrator.max_newton_iterations,
            rel_tolerance: p.integrator.rel_tolerance,
        };
        // Absolute tolerances: velocity [m/s], pressures [Pa], flow [m³/s].
        let atol = Unknowns::from([1e-10, 1e-10, 1e-10, 1e-3, 1e-3, 1e-14]);
        let mut y = s0.unknowns();
        y[3] = model::master_unknown(d, s0, drive);
        let res = newton(
            |y: &Unknowns, r: &mut Unknowns, j: &mut model::Jacobian| {
                model::residual(p, d, s0, &st, y, r, j)
            },
            &mut y,
            &atol,
            &np,
        );
        match res {
            Ok(_) => Ok(model::advance(p, d, s0, &st, &y)),
            Err(_) if depth < p.integrator.max_halvings => {
                let sm = 0.5 * (sa + sb);
                let mid = self.substep(s0, sa, sm, 0.5 * h, seal, depth + 1)?;
                self.substep(&mid, sm, sb, 0.5 * h, seal, depth + 1)
            }
            Err(e) => Err(HydraulicError(format!(
                "implicit step did not converge ({e:?}) after {depth} halvings, h={h:e} s"
            ))),
        }
    }

    fn compute_output(&self, seal_input_n: f64) -> HydraulicOutput {
        let p = &self.params;
        let s = &self.state;
        let f = model::forces(p, &self.derived, s, &s.unknowns(), 0.0, seal_input_n);
        let released = model::pedal_released(p, s.s_m);
        let clamp = 0.5 * (f.inner + f.outer);
        let k_torque = p.friction_faces * p.pad_friction_coefficient * p.effective_radius;
        let touching = f.inner > 0.0 || f.outer > 0.0;
        // Eq. 2 read literally: F_s = F_delta + f_s + f_x, the sliding resistances added to the
        // residual contact force while a pad touches the disc. In this dynamic model the
        // sliding resistances already act in the force balance (they hold up to f_s + f_x of
        // locked-in elastic force on the pads), so the literal sum is an upper bound.
        let eq2_normal = clamp
            + if touching {
                p.pad_groove_friction + p.guide_pin_friction
            } else {
                0.0
            };
        let inner_gap = p.pad_clearance - s.x_p;
        let outer_gap = p.outer_clearance_at_rest() + s.x_2;
        HydraulicOutput {
            piston_velocity_mps: s.v_p - s.v_1,
            piston_displacement_m: s.x_p - s.x_1,
            caliper_pressure_pa: s.p_c,
            brake_clearance_m: inner_gap,
            pad_contact_force_n: f.inner,
            braking_torque_nm: k_torque * clamp,
            drag_torque_nm: if released { k_torque * clamp } else { 0.0 },
            drag_torque_eq2_nm: if released { k_torque * eq2_normal } else { 0.0 },
            residual_pressure_pa: if released { s.p_c } else { 0.0 },
            outer_clearance_m: outer_gap,
            brake_clearance_double_m: inner_gap + outer_gap,
            outer_pad_contact_force_n: f.outer,
            master_pressure_pa: s.p_m,
            master_piston_travel_m: s.s_m,
            seal_force_n: f.seal,
            caliper_displacement_m: s.x_1,
            released,
        }
    }

    pub fn output(&self) -> HydraulicOutput {
        self.last
    }

    /// Fluid volume bookkeeping since construction (conservation check).
    pub fn volume_balance(&self) -> VolumeBalance {
        let p = &self.params;
        let d = &self.derived;
        let (s, i) = (&self.state, &self.initial);
        let circ = |dia: f64| std::f64::consts::PI * 0.25 * dia * dia;
        let v_hard = circ(p.hard_line_inner_diameter) * p.hard_line_length;
        let v_hose = circ(p.hose_inner_diameter) * p.hose_length;
        let fluid_m = (p.master_cylinder_dead_volume + v_hard) / p.fluid_bulk_modulus;
        let fluid_c = (p.caliper_dead_volume + v_hose) / p.fluid_bulk_modulus;
        let (dpm, dpc) = (s.p_m - i.p_m, s.p_c - i.p_c);
        let other = p.other_wheels_compliance * dpm;
        VolumeBalance {
            master_swept: d.area_master * (s.s_m - i.s_m),
            reservoir_inflow: s.reservoir_inflow - i.reservoir_inflow,
            caliper_piston: d.area_caliper * ((s.x_p - s.x_1) - (i.x_p - i.x_1)),
            fluid_compression: fluid_m * dpm + fluid_c * dpc,
            line_expansion: (d.compliance_master - fluid_m - p.other_wheels_compliance) * dpm
                + (d.compliance_caliper - fluid_c) * dpc,
            other_wheels: other,
            thermal_expansion: d.thermal_volume_per_k * (s.fluid_dt - i.fluid_dt),
        }
    }
}
