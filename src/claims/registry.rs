//! Checker names, as written in the `checker` field of a claim file, mapped to
//! the functions that compute a verdict.

use super::params::Params;
use super::{checks, ClaimError, Outcome};

/// A checker: reads its tier parameters, computes, returns an outcome.
pub type Checker = fn(&Params) -> Result<Outcome, ClaimError>;

/// Every registered checker.
pub const CHECKERS: &[(&str, Checker)] = &[
    ("hadamard_01_bound", checks::hadamard::bound_01),
    ("hadamard_attained_iff", checks::attained::attained_iff),
    ("circulant_core", checks::families::circulant_core),
    ("dmbc_spectrum", checks::families::dmbc_spectrum),
    ("paley_euler", checks::families::paley_euler),
    ("quartic_octic_flat", checks::families::quartic_octic_flat),
    ("phase_array_flat", checks::phase::phase_array_flat),
    ("xor_2d_flat", checks::xor2d::xor_2d_flat),
    ("maxdet_table", checks::maxdet::maxdet_table),
    ("greedy_gap", checks::maxdet::greedy_gap),
    ("satellites", checks::maxdet::satellites),
    ("pinhole_mi", checks::info::pinhole_mi),
    ("lens_mi", checks::info::lens_mi),
    ("lens_beats_masks", checks::info::lens_beats_masks),
    ("sf_limit_iid", checks::info::sf_limit_iid),
    ("sf_limit_correlated", checks::info::sf_limit_correlated),
    ("random_onoff_limit", checks::info::random_onoff_limit),
    ("random_uniform_limit", checks::info::random_uniform_limit),
    ("pstar", checks::info::pstar_claim),
    ("uniform_vs_onoff", checks::info::uniform_vs_onoff),
    ("random_onoff_correlated", checks::info::random_onoff_correlated),
    ("beta_raises_pstar", checks::info::beta_raises_pstar),
    ("mse_mi_agree", checks::design::mse_mi_agree),
    ("pinhole_optimal_size", checks::design::pinhole_optimal_size),
    ("edge_vs_pinhole", checks::design::edge_vs_pinhole),
    ("ura_menu", checks::design::ura_menu),
    ("effective_pixels", checks::design::effective_pixels),
    ("szego_parter", checks::toeplitz::szego_parter),
    ("grey_entries", checks::grey::grey_entries),
    ("half_light", checks::paraxial::half_light),
    ("sf_vs_random", checks::reconstruction::sf_vs_random),
    ("stretched_vs_averaged", checks::geometry::stretched_vs_averaged),
    ("depth_robust", checks::geometry::depth_robust),
    ("near_field_switch", checks::geometry::near_field_switch),
    ("nonplanar_occluder", checks::geometry::nonplanar_occluder),
    ("flat_glass", checks::geometry::flat_glass),
    ("separable_rank1", checks::separable::separable_rank1),
    ("equivalent_occluders", checks::separable::equivalent_occluders),
    ("paraxial_16pct", checks::paraxial::paraxial_16pct),
];

/// The checker registered under `name`.
pub fn lookup(name: &str) -> Option<Checker> {
    CHECKERS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}
