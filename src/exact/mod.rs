//! Exact (integer) arithmetic on masks: periodic correlations, difference sets
//! and spectral flatness, determinants of circulants, and Hadamard's bound.
//!
//! Nothing in this module decides a fact with a float: floats appear only as
//! decimal summaries printed beside an exact integer result.

pub mod bits;
pub mod correlation;
pub mod cyclotomic;
pub mod det;
pub mod diffset;
pub mod dsearch;
pub mod hadamard;
pub mod perfect;
pub mod phase;
pub mod pm1;
pub mod rank;
pub mod shadow;
pub mod stochastic;

pub use correlation::{cross_correlation, periodic_autocorrelation};
pub use diffset::{flatness_1d, Flatness1D};
