//! Numerical kernels that know nothing of seals: each iterative solver takes a `Params`
//! struct with `Default` and returns an `Info` or a typed error; each is tested on
//! manufactured solutions.

pub mod banded;
pub mod continuation;
pub mod dense_newton;
pub mod diffusion;
pub mod gaussian;
pub mod newton;
pub mod quadrature;
pub mod root;
pub mod sor;
pub mod stats;

/// The largest of `xs` and `floor`, for finite values, in four lanes: a running
/// `f64::max` stays serial (its NaN rule fixes the order), this vectorises.
pub fn largest(xs: &[f64], floor: f64) -> f64 {
    let above = |m: f64, x: &f64| if *x > m { *x } else { m };
    let mut lanes = [floor; 4];
    let chunks = xs.chunks_exact(4);
    let m = chunks.remainder().iter().fold(floor, above);
    for c in chunks {
        for (l, x) in lanes.iter_mut().zip(c) {
            *l = above(*l, x);
        }
    }
    lanes.iter().fold(m, above)
}

#[cfg(test)]
mod tests {
    /// Against the serial fold, for every length 0..=9 and the largest value at every place
    /// (lanes, remainder), and the floor when it is larger than every value.
    #[test]
    fn largest_is_the_serial_max() {
        for n in 0..=9 {
            for at in 0..n.max(1) {
                let xs: Vec<f64> = (0..n)
                    .map(|i| if i == at { 7.5 } else { i as f64 * 0.1 })
                    .collect();
                let serial = xs.iter().cloned().fold(0.0, f64::max);
                assert_eq!(super::largest(&xs, 0.0), serial, "n {n}, at {at}");
                assert_eq!(super::largest(&xs, 9.0), 9.0, "n {n}");
            }
        }
    }
}
