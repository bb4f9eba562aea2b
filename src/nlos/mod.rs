//! Occluder-based non-line-of-sight cameras (thesis chapter 4): the corner camera (4.1), the
//! effect of corner-location errors on it (4.2.1) and the doorway (stereo) camera (4.2.2), and blind occluder estimation from video (4.5).
//!
//! - [`blind`]: blind occluder estimation from video and scene reconstruction (4.5).
//! - [`corner`]: the floor's forward model around a wall edge, the wedge-averaged MAP
//!   reconstruction and its estimation gain.
//! - [`corner_error`]: the estimated angle of a misplaced corner, in closed form and by ray
//!   geometry, its domain and its error law.
//! - [`lightfield`]: the flatland light-field transfer with and without an occluder (4.3-4.4).
//! - [`stereo`]: triangulation from the two edges of a doorway and its depth errors.
//! - [`video`]: floor videos as files (`.npy`, PNG folders) and space-time pictures.

pub mod blind;
pub mod corner;
pub mod corner_error;
pub mod lightfield;
pub mod stereo;
pub mod video;
