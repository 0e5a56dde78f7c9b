//! Tests of the banded LU with partial pivoting (src/numerics/banded.rs) against nalgebra's
//! dense LU on random banded matrices, including ones that need row interchanges.

use sealdrag::numerics::banded::{BandedError, BandedLu};

/// SplitMix64 uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// An n × n matrix of bandwidths (kl, ku), as banded and as dense: entry (r, c) of the band
/// is `entry(r, c, u)` with u uniform in [−0.5, 0.5) from `rng`, drawn row by row.
fn random_banded(
    n: usize,
    (kl, ku): (usize, usize),
    rng: &mut Rng,
    entry: impl Fn(usize, usize, f64) -> f64,
) -> (BandedLu, nalgebra::DMatrix<f64>) {
    let mut m = BandedLu::new(n, kl, ku);
    let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
    for r in 0..n {
        for c in r.saturating_sub(kl)..=(r + ku).min(n - 1) {
            let v = entry(r, c, rng.next_f64() - 0.5);
            m.add(r, c, v).unwrap();
            dense[(r, c)] = v;
        }
    }
    (m, dense)
}

#[test]
fn matches_dense_lu_on_random_banded_matrices() {
    for &(n, kl, ku, weak_diag) in &[
        (40, 2, 3, true),
        (40, 2, 3, false),
        (1, 0, 0, false),
        (7, 0, 2, false),
        (9, 3, 0, false),
        (9, 3, 1, true),
        (25, 1, 1, true),
        (160, 2, 3, true),
        (12, 5, 4, true),
    ] {
        let mut rng = Rng(n as u64 * 7 + kl as u64);
        let (mut m, dense) = random_banded(n, (kl, ku), &mut rng, |r, c, v| match r == c {
            // A small diagonal forces row interchanges where there are sub-diagonals.
            true if weak_diag => 1e-3 * v,
            true => v + 3.0,
            false => v,
        });
        let b: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
        let exact = dense
            .clone()
            .lu()
            .solve(&nalgebra::DVector::from_vec(b.clone()))
            .unwrap_or_else(|| panic!("n={n} kl={kl} ku={ku}: nalgebra says singular"));
        assert_eq!(m.get(0, 0), dense[(0, 0)]);
        m.factor().unwrap();
        let mut x = b.clone();
        m.solve(&mut x).unwrap();
        let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = x
            .iter()
            .zip(exact.iter())
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
        assert!(err < 1e-10 * scale, "n={n} kl={kl} ku={ku}: {err:e}");
        // Residual check independent of nalgebra's answer.
        let xv = nalgebra::DVector::from_vec(x.clone());
        let r = &dense * &xv - nalgebra::DVector::from_vec(b);
        assert!(r.amax() < 1e-10, "residual {}", r.amax());
        // A second right-hand side with the same factors.
        let mut y = vec![1.0; n];
        m.solve(&mut y).unwrap();
        let ry = &dense * nalgebra::DVector::from_vec(y) - nalgebra::DVector::from_element(n, 1.0);
        assert!(ry.amax() < 1e-9, "second rhs residual {}", ry.amax());
    }
}

#[test]
fn singular_out_of_band_and_misuse_are_errors() {
    let mut m = BandedLu::new(4, 1, 1);
    assert!(matches!(m.add(0, 2, 1.0), Err(BandedError::Shape(_))));
    assert!(matches!(m.add(3, 1, 1.0), Err(BandedError::Shape(_))));
    assert!(matches!(m.add(4, 4, 1.0), Err(BandedError::Shape(_))));
    assert_eq!(m.get(0, 3), 0.0);
    let mut b = vec![0.0; 4];
    assert!(matches!(m.solve(&mut b), Err(BandedError::Shape(_))));
    // Column 2 all zero: singular there.
    for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1), (3, 3)] {
        m.add(r, c, 1.0 + r as f64 + 2.0 * c as f64).unwrap();
    }
    assert_eq!(m.factor(), Err(BandedError::Singular { column: 2 }));
    m.clear();
    for r in 0..4 {
        m.add(r, r, 2.0).unwrap();
    }
    m.add(1, 1, f64::NAN).unwrap();
    assert!(matches!(m.factor(), Err(BandedError::Singular { .. })));
    m.clear();
    for r in 0..4 {
        m.add(r, r, 2.0).unwrap();
    }
    m.factor().unwrap();
    let mut short = vec![0.0; 3];
    assert!(matches!(m.solve(&mut short), Err(BandedError::Shape(_))));
    let mut b = vec![2.0, 4.0, 6.0, 8.0];
    m.solve(&mut b).unwrap();
    assert_eq!(b, vec![1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn row_equilibration_keeps_the_solution_and_handles_mixed_units() {
    // Rows scaled by 1e12 and 1e-6 (Pa/m² next to Pa): equilibration must not change x.
    let n = 10;
    let (mut m, dense) = random_banded(n, (2, 3), &mut Rng(5), |r, c, v| {
        let scale = if r % 2 == 0 { 1e12 } else { 1e-6 };
        scale * (v + if r == c { 2.0 } else { 0.0 })
    });
    let b: Vec<f64> = (0..n)
        .map(|r| if r % 2 == 0 { 1e12 } else { 1e-6 } * (r as f64 - 4.5))
        .collect();
    let exact = dense
        .lu()
        .solve(&nalgebra::DVector::from_vec(b.clone()))
        .unwrap();
    let mut x = b.clone();
    m.divide_rows_by_max(&mut x).unwrap();
    m.factor().unwrap();
    m.solve(&mut x).unwrap();
    for (a, e) in x.iter().zip(exact.iter()) {
        assert!((a - e).abs() < 1e-10 * e.abs().max(1.0), "{a} vs {e}");
    }
    assert!(m.divide_rows_by_max(&mut [0.0; 3]).is_err());
}

/// log10|det| and its sign from the banded factors against nalgebra's dense determinant
/// (random banded matrices with a weak diagonal, so row interchanges flip the sign), and
/// the closed form det = n + 1 of the tridiagonal (−1, 2, −1) matrix (a second difference).
#[test]
fn log10_det_matches_dense_determinant() {
    for &(n, kl, ku) in &[(40, 2, 3), (9, 3, 1), (12, 1, 2)] {
        let mut rng = Rng(n as u64 * 13 + ku as u64);
        let (mut m, dense) =
            random_banded(
                n,
                (kl, ku),
                &mut rng,
                |r, c, v| {
                    if r == c { 1e-3 * v } else { v }
                },
            );
        assert_eq!(m.log10_det(), None, "before factoring");
        m.factor().unwrap();
        let (lg, sign) = m.log10_det().unwrap();
        let det = dense.determinant();
        assert_eq!(sign, det.signum(), "n={n}: sign");
        assert!(
            (lg - det.abs().log10()).abs() < 1e-9,
            "n={n}: {lg} vs {det}"
        );
    }
    let n = 30;
    let mut m = BandedLu::new(n, 1, 1);
    for r in 0..n {
        m.add(r, r, 2.0).unwrap();
        if r + 1 < n {
            m.add(r, r + 1, -1.0).unwrap();
            m.add(r + 1, r, -1.0).unwrap();
        }
    }
    m.factor().unwrap();
    let (lg, sign) = m.log10_det().unwrap();
    assert_eq!(sign, 1.0);
    assert!((lg - 31f64.log10()).abs() < 1e-12, "{lg}");
}

/// Row division by the largest magnitude: each row of the result has largest |entry| 1 and
/// the solution of the scaled system is that of the original (scaling rows of A and b alike).
#[test]
fn divide_rows_by_max_keeps_the_solution() {
    let n = 10;
    let mut rng = Rng(99);
    let mut a = BandedLu::new(n, 2, 3);
    let mut plain = BandedLu::new(n, 2, 3);
    let mut b = vec![0.0; n];
    for (r, br) in b.iter_mut().enumerate() {
        // Rows in wildly different units, as the Reynolds and balance rows are.
        let unit = if r % 2 == 0 { 1e12 } else { 1e-3 };
        for c in r.saturating_sub(2)..=(r + 3).min(n - 1) {
            let v = unit * (rng.next_f64() - 0.5 + if r == c { 3.0 } else { 0.0 });
            a.add(r, c, v).unwrap();
            plain.add(r, c, v).unwrap();
        }
        *br = unit * (rng.next_f64() - 0.5);
    }
    let mut b_plain = b.clone();
    a.divide_rows_by_max(&mut b).unwrap();
    for r in 0..n {
        let mx = (0..n).fold(0.0f64, |m, c| m.max(a.get(r, c).abs()));
        assert_eq!(mx, 1.0, "row {r}");
    }
    assert!(a.divide_rows_by_max(&mut [0.0; 3]).is_err());
    a.factor().unwrap();
    a.solve(&mut b).unwrap();
    plain.factor().unwrap();
    plain.solve(&mut b_plain).unwrap();
    for (x, y) in b.iter().zip(&b_plain) {
        assert!((x - y).abs() < 1e-10 * (1.0 + y.abs()), "{x} vs {y}");
    }
}
