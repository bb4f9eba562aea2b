//! umbra: checks, evaluates and simulates the theory of occluder-based
//! (coded-aperture) imaging, after A. B. Yedidia, *Analysis and Optimization of
//! Occluder-Based Imaging* (MIT PhD thesis, 2020), chapter 3.
//!
//! Module map (see `docs/architecture.md`):
//! - [`numtheory`]: exact `u64` number theory (primality, primitive roots, residue classes).

pub mod accuracy;
pub mod claims;
pub mod design;
pub mod exact;
pub mod families;
pub mod info;
pub mod io;
pub mod mask;
pub mod maxdet;
pub mod numtheory;
pub mod plot;
pub mod sim;
pub mod stats;
