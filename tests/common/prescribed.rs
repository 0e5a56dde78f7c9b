//! The contact at a film prescribed by the test instead of the coupled balance: a uniform
//! mean-plane separation h everywhere, no deformation. Only the Reynolds equation (eqs. 3–5,
//! 29) is solved, by the paper's projected point SOR (β_h), Picard-iterated on the pressure
//! dependence of ρ and η (eq. 5), and the friction integrated (eqs. 31–32): the analytical
//! limits of tests/seal_physics.rs (Couette, Poiseuille, a linear pressure) test the
//! product's Reynolds assembly, flow gap and friction integral on it.

use sealdrag::numerics::sor::{self, SorParams};
use sealdrag::seal::contact::Asperity;
use sealdrag::seal::film::flow_gap;
use sealdrag::seal::friction::{self, FrictionFields};
use sealdrag::seal::reynolds::ReynoldsSystem;
use sealdrag::seal::solution::{api_force, paper_velocity};
use sealdrag::seal::{SealInput, SealParams, fluid, static_pressure};

/// What the limits read of a prescribed-film solve.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedFilm {
    /// Viscous (Couette + Poiseuille) and asperity friction \[N\], API sign.
    pub friction_viscous_n: f64,
    pub friction_asperity_n: f64,
    /// Real contact width W_c (eq. 33) \[m\].
    pub contact_width_m: f64,
    /// Grid and fluid pressure \[Pa\] (row-major, x fastest).
    pub nx: usize,
    pub ny: usize,
    pub fluid_pressure_pa: Vec<f64>,
}

/// The contact at the uniform separation `h_m` \[m\] (module docs); `None` if the Picard
/// iteration does not settle within 50 rounds or SOR fails.
pub fn uniform_film(p: &SealParams, input: &SealInput, h_m: f64) -> Option<PrescribedFilm> {
    let (nx, ny) = (p.nx(), p.ny());
    let n = nx * ny;
    let p_cyl = input.pressure_pa;
    let stat = static_pressure::static_contact(p, p_cyl, input.temperature_c, ny);
    let wc = stat.contact_width_m;
    let (dx, dy) = (
        std::f64::consts::PI * p.piston_diameter_m / nx as f64,
        wc / ny as f64,
    );
    let sigma = p.composite_roughness_m();
    let t = vec![h_m / sigma; n];
    let (g, _) = flow_gap(
        sigma,
        h_m / sigma,
        p.film_gap_floor_ratio * sigma,
        p.flow_model(),
    );
    let gap = vec![g; n];
    let eta0 = fluid::viscosity0_pas(p, input.temperature_c);
    let v = paper_velocity(input.velocity_mps);
    let p_sc_max = stat.profile_pa.iter().cloned().fold(0.0, f64::max);
    let pscale = p_cyl.abs().max(p_sc_max).max(1.0);
    let sp = SorParams {
        omega: p.reynolds_sor_factor,
        tolerance: p.linear_tolerance,
        abs_floor: pscale,
        max_sweeps: p.linear_max_sweeps as usize,
        lower_bound: p.cavitation_pressure_pa,
    };
    // Start: the linear pressure of eq. 23's state.
    let mut pf: Vec<f64> = (0..n)
        .map(|k| p_cyl * ((k / nx) as f64 + 0.5) / ny as f64)
        .collect();
    let mut reyn = ReynoldsSystem::default();
    let mut settled = false;
    for _ in 0..50 {
        reyn.assemble(p, nx, ny, dy, eta0, v, &gap, &pf);
        let mut next = pf.clone();
        sor::solve(&reyn.problem(nx, ny, dx, dy, p_cyl), &mut next, &sp).ok()?;
        let dp = next
            .iter()
            .zip(&pf)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        pf = next;
        if dp / pscale < p.tolerance {
            settled = true;
            break;
        }
    }
    if !settled {
        return None;
    }
    let e_comp = Asperity::composite_modulus_pa(
        p.piston_youngs_modulus_pa,
        p.piston_poisson_ratio,
        stat.seal_modulus_pa,
        p.seal_poisson_ratio,
    );
    let asp = Asperity::new(
        p.asperity_density_radius_roughness,
        e_comp,
        sigma,
        p.asperity_radius_m,
    );
    let pc = vec![asp.pressure(h_m / sigma); n];
    let eta: Vec<f64> = pf
        .iter()
        .map(|&x| fluid::viscosity_pas(p, eta0, x))
        .collect();
    let fr = friction::integrate(
        &FrictionFields {
            nx,
            ny,
            dx,
            dy,
            t: &t,
            gap: &gap,
            p_f: &pf,
            p_low: 0.0,
            p_high: p_cyl,
            p_c: &pc,
            eta: &eta,
        },
        v,
        p.dry_friction_coefficient,
    );
    Some(PrescribedFilm {
        friction_viscous_n: api_force(fr.couette_n + fr.poiseuille_n),
        friction_asperity_n: api_force(fr.asperity_n),
        contact_width_m: wc,
        nx,
        ny,
        fluid_pressure_pa: pf,
    })
}
