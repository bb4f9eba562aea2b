//! Checkers of the claims catalog, grouped by the mathematics they check.

pub mod attained;
pub mod design;
pub mod families;
pub mod geometry;
pub mod grey;
pub mod hadamard;
pub mod info;
pub mod maxdet;
pub mod paraxial;
pub mod phase;
pub mod reconstruction;
pub mod separable;
pub mod toeplitz;
pub mod xor2d;
