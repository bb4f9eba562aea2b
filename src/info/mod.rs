//! Numerical information theory of masks (seed 3.1, 3.6-3.10): floating-point
//! spectra, mutual information and MSE. Every function states its accuracy.

pub mod spectrum;
