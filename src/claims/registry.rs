//! Checker names, as written in the `checker` field of a claim file, mapped to the parameter
//! struct that implements [`Check`] for them.

use super::params::{parse, Check};
use super::{checks, ClaimError, Outcome};

/// A registered checker: validation of a parameter table, and the run itself.
#[derive(Clone, Copy)]
pub struct Entry {
    /// The name claim files use.
    pub name: &'static str,
    /// Deserialise the table (no computation): catches bad claim files before any run.
    pub validate: fn(&toml::Table) -> Result<(), ClaimError>,
    /// Deserialise and run.
    pub run: fn(&toml::Table) -> Result<Outcome, ClaimError>,
}

fn validate<C: Check>(t: &toml::Table) -> Result<(), ClaimError> {
    super::params::check_table(t)?;
    parse::<C>(t)?.check_ranges()
}

fn run<C: Check>(t: &toml::Table) -> Result<Outcome, ClaimError> {
    super::params::check_table(t)?;
    let c = parse::<C>(t)?;
    c.check_ranges()?;
    c.run()
}

fn entry<C: Check>(name: &'static str) -> Entry {
    Entry {
        name,
        validate: validate::<C>,
        run: run::<C>,
    }
}

/// Every registered checker.
pub fn checkers() -> Vec<Entry> {
    use checks::*;
    vec![
        entry::<hadamard::Bound01>("hadamard_01_bound"),
        entry::<attained::AttainedIff>("hadamard_attained_iff"),
        entry::<families::CirculantCore>("circulant_core"),
        entry::<families::DmbcSpectrum>("dmbc_spectrum"),
        entry::<families::PaleyEuler>("paley_euler"),
        entry::<families::QuarticOcticFlat>("quartic_octic_flat"),
        entry::<phase::PhaseArrayFlat>("phase_array_flat"),
        entry::<xor2d::Xor2dFlat>("xor_2d_flat"),
        entry::<maxdet::MaxdetTable>("maxdet_table"),
        entry::<maxdet::GreedyGap>("greedy_gap"),
        entry::<maxdet::Satellites>("satellites"),
        entry::<info::PinholeMi>("pinhole_mi"),
        entry::<info::LensMi>("lens_mi"),
        entry::<info::LensBeatsMasks>("lens_beats_masks"),
        entry::<info::LensRedirect>("lens_redirect"),
        entry::<info::FlatCorrelatedFinite>("flat_correlated_finite"),
        entry::<info::PinholeLimitSeries>("pinhole_limit_series"),
        entry::<info::SfLimitIid>("sf_limit_iid"),
        entry::<info::SfLimitCorrelated>("sf_limit_correlated"),
        entry::<info::RandomOnoffLimit>("random_onoff_limit"),
        entry::<info::RandomUniformLimit>("random_uniform_limit"),
        entry::<info::Pstar>("pstar"),
        entry::<info::UniformVsOnoff>("uniform_vs_onoff"),
        entry::<info::RandomOnoffCorrelated>("random_onoff_correlated"),
        entry::<info::BetaRaisesPstar>("beta_raises_pstar"),
        entry::<design::MseMiAgree>("mse_mi_agree"),
        entry::<design::PinholeOptimalSize>("pinhole_optimal_size"),
        entry::<design::EdgeVsPinhole>("edge_vs_pinhole"),
        entry::<design::UraMenu>("ura_menu"),
        entry::<design::EffectivePixels>("effective_pixels"),
        entry::<toeplitz::SzegoParter>("szego_parter"),
        entry::<grey::GreyEntries>("grey_entries"),
        entry::<paraxial::HalfLight>("half_light"),
        entry::<paraxial::Paraxial16pct>("paraxial_16pct"),
        entry::<reconstruction::SfVsRandom>("sf_vs_random"),
        entry::<reconstruction::LmmsePrinted>("lmmse_printed"),
        entry::<geometry::StretchedVsAveraged>("stretched_vs_averaged"),
        entry::<geometry::DepthRobust>("depth_robust"),
        entry::<geometry::FocalPoints>("focal_points"),
        entry::<geometry::GlassFrameCount>("glass_frame_count"),
        entry::<geometry::SkewLowersRank>("skew_lowers_rank"),
        entry::<geometry::IntegrationGainCheck>("integration_gain"),
        entry::<geometry::NearFieldSwitch>("near_field_switch"),
        entry::<geometry::NonplanarOccluder>("nonplanar_occluder"),
        entry::<geometry::FlatGlass>("flat_glass"),
        entry::<separable::SeparableRank1>("separable_rank1"),
        entry::<separable::ReconstructionCost>("reconstruction_cost"),
        entry::<lightfield::LightFieldFit>("lightfield_fit"),
        entry::<nlos::CornerErrorMean>("corner_error_mean"),
        entry::<nlos::CornerErrorStd>("corner_error_std"),
        entry::<nlos::StereoCentred>("stereo_depth_centred"),
        entry::<nlos::StereoSingleError>("stereo_single_error"),
        entry::<nlos::CornerGain>("corner_gain"),
        entry::<nlos::CornerWedgeVariance>("corner_wedge_variance"),
        entry::<nlos::CornerMeanFrame>("corner_mean_frame"),
        entry::<nlos::LightFieldRowDeficient>("lightfield_row_deficient"),
        entry::<nlos::LightFieldConditioning>("lightfield_conditioning"),
        entry::<blind::BlindIdealSparse>("blind_ideal_sparse"),
        entry::<blind::BlindIterations>("blind_iterations"),
        entry::<blind::BlindLambda>("blind_lambda"),
        entry::<blind::BlindSceneSize>("blind_scene_size"),
        entry::<blind::BlindRecoveredVsTrue>("blind_recovered_vs_true"),
        entry::<blind::PhaseRetrievalLimit>("phase_retrieval_limit"),
        entry::<blind::BlindJointDescent>("blind_joint_descent"),
        entry::<blind::OnlineReplacement>("online_replacement"),
        entry::<blind::OnlineUniformity>("online_uniformity"),
        entry::<separable::EquivalentOccluders>("equivalent_occluders"),
        entry::<hadamard::PmOneDetDivisible>("pm1_det_divisible"),
        entry::<hadamard::HadamardSharp>("hadamard_sharp"),
        entry::<hadamard::LeftStochasticDet>("left_stochastic_det"),
        entry::<families::PaleyNearby>("paley_nearby"),
        entry::<circulant::CirculantOnce>("circulant_once"),
        entry::<circulant::DmbcRowsEquidistant>("dmbc_rows_equidistant"),
        entry::<maxdet::GreedySteps>("greedy_steps"),
        entry::<info::LogSinIntegral>("log_sin_integral"),
        entry::<occluders::DmbcBestToeplitz>("dmbc_best_toeplitz"),
        entry::<occluders::NearFieldFlippedPinhole>("near_field_flipped_pinhole"),
        entry::<occluders::ConstantRanking>("constant_ranking"),
        entry::<info::PriorResolution>("prior_resolution"),
        entry::<phase::QuadraticOptimal>("quadratic_optimal"),
        entry::<design::HighSnrFlat>("high_snr_flat"),
        entry::<design::SfOptimalAnySnr>("sf_optimal_any_snr"),
        entry::<discretisation::NonbinaryEntries>("nonbinary_entries"),
        entry::<paraxial::ParaxialConsistent>("paraxial_consistent"),
        entry::<info::PstarLowSnr>("pstar_low_snr"),
        entry::<design::PinholeShrinks>("pinhole_shrinks"),
        entry::<geometry::NearFieldProduct>("near_field_product"),
        entry::<design::BoxSpectrum>("box_spectrum"),
    ]
}

/// The checker registered under `name`.
pub fn lookup(name: &str) -> Option<Entry> {
    checkers().into_iter().find(|e| e.name == name)
}
