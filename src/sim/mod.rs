//! The simulator (thesis 1.3, 1.4, 3.6, 3.7.5, 3.11, 3.12, 3.16, 3.18): scene files, the effects
//! a geometry calls for, the cheapest exact transfer operator for them, and end-to-end LMMSE
//! reconstructions.
//!
//! - [`scene`]: the TOML scene format and its validation;
//! - [`geometry`]: flatland positions, ray crossings, near-field falloff;
//! - [`plan`]: which effects are present, which operator represents them and which solver
//!   reconstructs, as a value ([`plan::Plan`]) before anything is built;
//! - [`discretisation`]: the prior scale and noise variance on the planned grids;
//! - [`operator`]: the representations (circulant, Toeplitz, dense, depth stack, separable,
//!   2D circulant) with fast products and their dense matrices;
//! - [`prior`]: stationary Gaussian scenes and noise from seeded streams;
//! - [`reconstruct`]: LMMSE by Wiener gains, Kronecker eigen-solves, Cholesky or CG;
//! - [`run`]: sample, observe, reconstruct, measure; [`picture`]: PNG and SVG output.

pub mod averaged;
pub mod builders;
pub mod compare;
pub mod cost;
pub mod discretisation;
pub mod equivalent;
pub mod geometry;
pub mod glass;
pub mod integration;
pub mod layers;
pub mod lightfield;
pub mod occluder;
pub mod operator;
pub mod picture;
pub mod plan;
pub mod prior;
pub mod reconstruct;
pub mod run;
pub mod scene;
