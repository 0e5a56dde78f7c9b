//! Table 6's drag indices and the QC/T 592-2013 verdict (§5.2), applied in the disc frame.

use super::AssessError;
use serde::Serialize;

/// Thresholds of the verdict (paper §5.2 after QC/T 592-2013).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerdictLimits {
    /// Single-side brake clearance: a piston that stays further out than this has not let
    /// the pad leave the disc [m] (paper: 0.12 mm).
    pub single_side_clearance_m: f64,
    /// Drag-torque threshold, reached or exceeded = drag [N·m] (QC/T 592-2013: 5 N·m).
    pub drag_torque_nm: f64,
}

impl Default for VerdictLimits {
    fn default() -> Self {
        Self {
            single_side_clearance_m: 0.12e-3,
            drag_torque_nm: 5.0,
        }
    }
}

/// Which criterion fired. Criteria (paper §5.2 after QC/T 592-2013, applied in the frame of
/// the disc, DESIGN §5): the inner pad is still loaded at the end, or the piston's advance
/// relative to the disc exceeds the single-side clearance, or the drag torque reaches the
/// threshold. In the paper's lumped layout "piston displacement > 0.12 mm" is the same test
/// as the advance; in a floating caliper the travel in the bore also holds the housing's
/// slide and is not compared with a clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Verdict {
    pub drag: bool,
    /// The inner (piston-side) pad carries a contact force at the end.
    pub by_inner_pad: bool,
    /// The piston's advance relative to the disc exceeds the single-side clearance.
    pub by_advance: bool,
    /// The drag torque reaches the torque threshold.
    pub by_torque: bool,
}

impl Verdict {
    /// The criteria that fired, `+`-joined in a fixed order (`torque`, `inner_pad_loaded`,
    /// `piston_advance`), or `none`.
    pub fn reason(&self) -> String {
        let names: Vec<&str> = [
            (self.by_torque, "torque"),
            (self.by_inner_pad, "inner_pad_loaded"),
            (self.by_advance, "piston_advance"),
        ]
        .iter()
        .filter(|(b, _)| *b)
        .map(|(_, n)| *n)
        .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join("+")
        }
    }
}

/// The verdict from the end state in the disc frame: `advance_m` is the piston's advance
/// towards the disc since the start of the first apply (disc frame), `inner_pad_force_n` the
/// inner pad's contact force at the end, `drag_torque_nm` the steady drag torque. Drag when
/// the pad is loaded, the advance *exceeds* the clearance, or the torque *reaches* the
/// threshold (the paper's wording, §5.2). Non-finite inputs are an error rather than a silent
/// "no drag".
pub fn verdict(
    advance_m: f64,
    inner_pad_force_n: f64,
    drag_torque_nm: f64,
    limits: &VerdictLimits,
) -> Result<Verdict, AssessError> {
    if !advance_m.is_finite() || !inner_pad_force_n.is_finite() || !drag_torque_nm.is_finite() {
        return Err(AssessError::Result(format!(
            "verdict of non-finite indices: advance {advance_m} m, inner pad force \
             {inner_pad_force_n} N, torque {drag_torque_nm} N·m"
        )));
    }
    let by_inner_pad = inner_pad_force_n > 0.0;
    let by_advance = advance_m > limits.single_side_clearance_m;
    let by_torque = drag_torque_nm >= limits.drag_torque_nm;
    Ok(Verdict {
        drag: by_inner_pad || by_advance || by_torque,
        by_inner_pad,
        by_advance,
        by_torque,
    })
}

/// The constants of the paper's eq. 1/2 read as written: one rubbing face,
/// `T = μ·R_e·(F_Δ + f_s + f_x)` with F_Δ the inner pad's residual contact force, while a pad
/// touches the disc (Table 2: μ = 0.38, R_e = 0.1 m, f_s = 12 N, f_x = 8 N, as the hydraulic
/// model's parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTorque {
    pub mu: f64,
    pub effective_radius_m: f64,
    /// f_s + f_x [N].
    pub sliding_resistances_n: f64,
}

impl PaperTorque {
    pub fn of(h: &crate::hydraulics::HydraulicParams) -> Self {
        Self {
            mu: h.pad_friction_coefficient,
            effective_radius_m: h.effective_radius,
            sliding_resistances_n: h.pad_groove_friction + h.guide_pin_friction,
        }
    }
    /// Eq. 1 with eq. 2's F_s, one face; 0 when neither pad touches.
    pub fn torque_nm(&self, inner_pad_force_n: f64, outer_clearance_m: f64) -> f64 {
        if inner_pad_force_n > 0.0 || outer_clearance_m < 0.0 {
            self.mu * self.effective_radius_m * (inner_pad_force_n + self.sliding_resistances_n)
        } else {
            0.0
        }
    }
}

impl Default for PaperTorque {
    fn default() -> Self {
        Self::of(&crate::hydraulics::HydraulicParams::default())
    }
}

/// Table 6's indices of one condition, at the end of the settled run, and what the verdict
/// reads. Definitions (see `docs/assessment.md`):
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Indices {
    /// Steady residual drag torque at the end of the settled run [N·m]: eq. 1 on both pads'
    /// residual contact forces (the hydraulics' braking torque, which equals its
    /// `drag_torque` once the pedal is released and also counts a pedal still held).
    pub drag_torque_nm: f64,
    /// The paper's eq. 1/2 as written (one face, f_s + f_x added while a pad touches) [N·m].
    pub drag_torque_paper_nm: f64,
    /// Residual caliper pressure at the end of the settled run [Pa] (gauge).
    pub residual_pressure_pa: f64,
    /// Double-sided brake clearance: the sum of the inner (piston-side) and outer (finger-side)
    /// pad/disc gaps at the end of the settled run, negative = pads compressed [m]: the
    /// hydraulics' `brake_clearance_double` output.
    pub clearance_double_m: f64,
    /// Piston relative displacement in the bore (Table 6's column as the paper words it):
    /// piston position in the bore at the end minus at the start of the first apply [m].
    pub piston_displacement_m: f64,
    /// Piston advance relative to the disc: inner gap at the start of the first apply minus
    /// at the end [m] (what the verdict compares with the clearance).
    pub piston_advance_m: f64,
    /// Inner pad contact force at the end [N].
    pub inner_pad_force_n: f64,
    /// Largest caliper pressure of the run [Pa].
    pub peak_pressure_pa: f64,
    /// Restoring force of the first extension: the seal's breakaway at its start, as the
    /// seal's `restoring_force` output gives it when the first release begins [N] (the
    /// paper's, most likely: it quotes one value per condition).
    pub restoring_force_first_n: f64,
    /// Restoring force of the last extension, read when the last release begins [N].
    pub restoring_force_n: f64,
    /// Sliding resistance: the largest `sliding_resistance` output (largest friction during
    /// the retraction) from the start of the last release to the end of the run [N].
    pub sliding_resistance_n: f64,
    /// The paper's mechanism (§2.2, §5.2): the seal cannot pull the piston back when its
    /// restoring force (last extension) is below the sliding resistance. Reported beside the
    /// verdict, not a verdict.
    pub restoring_below_sliding: bool,
    pub verdict: Verdict,
}

/// Steady-state detection after release.
#[derive(Debug, Clone, PartialEq)]
pub struct SettleParams {
    /// Run at least this long after the end of the last release [s].
    pub min_settle_s: f64,
    /// Give up (and flag the run as not steady) after this long [s].
    pub max_settle_s: f64,
    /// Length of the window over which the indices must stay put [s].
    pub window_s: f64,
    /// Allowed range of piston displacement in one window [m] (1 % of the 0.12 mm threshold
    /// per window would be 1.2 µm; 0.1 µm keeps the index far inside that).
    pub tol_displacement_m: f64,
    /// Allowed range of drag torque in one window [N·m].
    pub tol_torque_nm: f64,
    /// Allowed range of caliper pressure in one window [Pa].
    pub tol_pressure_pa: f64,
}

impl Default for SettleParams {
    fn default() -> Self {
        Self {
            min_settle_s: 0.5,
            max_settle_s: 5.0,
            window_s: 0.25,
            tol_displacement_m: 1e-7,
            tol_torque_nm: 0.01,
            tol_pressure_pa: 100.0,
        }
    }
}

impl SettleParams {
    pub fn validate(&self) -> Result<(), AssessError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(ok(self.min_settle_s)
            && ok(self.max_settle_s)
            && self.window_s.is_finite()
            && self.window_s > 0.0
            && ok(self.tol_displacement_m)
            && ok(self.tol_torque_nm)
            && ok(self.tol_pressure_pa)
            && self.max_settle_s >= self.min_settle_s)
        {
            return Err(AssessError::Condition(format!(
                "settle parameters out of range: {self:?}"
            )));
        }
        Ok(())
    }
}

/// Running min/max of the watched quantities over one window.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Window {
    start_s: f64,
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Window {
    pub(crate) fn new(start_s: f64, x: [f64; 3]) -> Self {
        Self {
            start_s,
            lo: x,
            hi: x,
        }
    }
    pub(crate) fn push(&mut self, x: [f64; 3]) {
        for ((lo, hi), v) in self.lo.iter_mut().zip(self.hi.iter_mut()).zip(x) {
            *lo = lo.min(v);
            *hi = hi.max(v);
        }
    }
    pub(crate) fn elapsed(&self, t_s: f64) -> f64 {
        t_s - self.start_s
    }
    /// True when every watched range is within its tolerance.
    pub(crate) fn steady(&self, p: &SettleParams) -> bool {
        let tol = [p.tol_displacement_m, p.tol_torque_nm, p.tol_pressure_pa];
        (0..3).all(|i| self.hi[i] - self.lo[i] <= tol[i])
    }
}
