//! Numerical kernels that know nothing of seals: each iterative solver takes a `Params`
//! struct with `Default` and returns an `Info` or a typed error; each is tested on
//! manufactured solutions.

pub mod banded;
pub mod diffusion;
pub mod newton;
pub mod quadrature;
pub mod root;
pub mod sor;
