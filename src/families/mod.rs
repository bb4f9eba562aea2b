//! Constructions of spectrally flat 0/1 sequences (cyclic difference sets),
//! each returned with its provenance, plus the 2D XOR product, MURA arrays and
//! the complex chirp sequences.
//!
//! | family | n | (v, k, lambda) | thesis |
//! |---|---|---|---|
//! | `paley` | prime = 3 mod 4 | (p, (p-1)/2, (p-3)/4) | 3.2.2 |
//! | `paley-zero` | prime = 3 mod 4 | (p, (p+1)/2, (p+1)/4) | 3.2.2 |
//! | `twin-prime` | p(p+2), both prime | (v, (v-1)/2, (v-3)/4) | 3.2.2 |
//! | `twin-prime-complement` | p(p+2) | (v, (v+1)/2, (v+1)/4) | 3.2.2 |
//! | `singer` | 2^m - 1, m >= 2 | (v, (v+1)/2, (v+1)/4) | 3.2.2 |
//! | `hall-sextic` | prime 4x^2 + 27 | (p, (p+1)/2, (p+1)/4) | 3.2.2 |
//! | `chowla-quartic` | prime 4x^2 + 1, x odd | (p, (p-1)/4, (p-5)/16) | 3.9 |
//! | `lehmer-quartic-zero` | prime 4x^2 + 9, x odd | (p, (p+3)/4, (p+3)/16) | 3.9 |
//! | `lehmer-octic` | prime 8a^2+1 = 64b^2+9, a, b odd | (p, (p-1)/8, (p-9)/64) | 3.9 |
//! | `lehmer-octic-zero` | prime 8a^2+49 = 64b^2+441, a odd, b even | (p, (p+7)/8, (p+7)/64) | 3.9 |

pub mod arrays;
pub mod certify;
pub mod chirp;
pub mod coverage;
pub mod mura;
pub mod residue;
pub mod singer;
pub mod twin_prime;
pub mod xor2d;

use serde::Serialize;
use std::collections::BTreeMap;

/// A family of cyclic difference sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Quadratic residues modulo a prime `p = 3 mod 4` (Paley).
    Paley,
    /// Quadratic residues plus 0 (weight `(p+1)/2`, attains Hadamard's bound).
    PaleyZero,
    /// Twin-prime product `p(p+2)` (Stanton-Sprott / Whiteman), weight `(v-1)/2`.
    TwinPrime,
    /// Complement of the twin-prime set, weight `(v+1)/2`.
    TwinPrimeComplement,
    /// Singer: ones of an m-sequence of period `2^m - 1`.
    Singer,
    /// Hall's sextic residue set (complement form, weight `(p+1)/2`), `p = 4x^2 + 27`.
    HallSextic,
    /// Chowla: quartic residues, `p = 4x^2 + 1`, `x` odd.
    ChowlaQuartic,
    /// Lehmer: quartic residues plus 0, `p = 4x^2 + 9`, `x` odd.
    LehmerQuarticZero,
    /// Lehmer: octic residues, `p = 8a^2 + 1 = 64b^2 + 9`, `a, b` odd.
    LehmerOctic,
    /// Lehmer: octic residues plus 0, `p = 8a^2 + 49 = 64b^2 + 441`, `a` odd, `b` even.
    LehmerOcticZero,
}

/// Every family, in listing order.
pub const ALL_FAMILIES: [Family; 10] = [
    Family::Paley,
    Family::PaleyZero,
    Family::TwinPrime,
    Family::TwinPrimeComplement,
    Family::Singer,
    Family::HallSextic,
    Family::ChowlaQuartic,
    Family::LehmerQuarticZero,
    Family::LehmerOctic,
    Family::LehmerOcticZero,
];

/// Why a family cannot be built at a given `n`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{} cannot be built at n = {n}: requires {condition}", .family.name())]
pub struct ConditionError {
    /// The family asked for.
    pub family: Family,
    /// The length asked for.
    pub n: u64,
    /// The condition `n` fails, in words.
    pub condition: String,
}

/// What the families layer refuses: a length a family cannot be built at, a malformed family
/// argument, or a certificate that fails.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FamilyError {
    /// The family's condition on `n` fails.
    #[error(transparent)]
    Condition(#[from] ConditionError),
    /// A malformed or out-of-range argument (named in the message, with what is accepted).
    #[error("{0}")]
    Argument(String),
    /// A construction that does not certify (never expected; a failure is a defect).
    #[error("{0}")]
    Certificate(String),
}

/// A constructed sequence with its provenance.
#[derive(Debug, Clone, Serialize)]
pub struct Construction {
    /// Family.
    pub family: Family,
    /// Length `v`.
    pub n: u64,
    /// Parameters that witness the family condition (e.g. `p`, `x`, `m`, primitive polynomial).
    pub params: BTreeMap<String, u64>,
    /// The `(v, k, lambda)` the family promises (to be certified, not trusted).
    pub claimed: (u64, u64, u64),
    /// The 0/1 sequence.
    pub seq: Vec<u8>,
}

impl Family {
    /// Stable kebab-case name, as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::Paley => "paley",
            Family::PaleyZero => "paley-zero",
            Family::TwinPrime => "twin-prime",
            Family::TwinPrimeComplement => "twin-prime-complement",
            Family::Singer => "singer",
            Family::HallSextic => "hall-sextic",
            Family::ChowlaQuartic => "chowla-quartic",
            Family::LehmerQuarticZero => "lehmer-quartic-zero",
            Family::LehmerOctic => "lehmer-octic",
            Family::LehmerOcticZero => "lehmer-octic-zero",
        }
    }

    /// What the family's ones are, in words (how each differs from its sibling).
    pub fn describe(self) -> &'static str {
        match self {
            Family::Paley => "the nonzero squares mod p (weight (p-1)/2)",
            Family::PaleyZero => "the nonzero squares mod p and 0 (weight (p+1)/2; attains Hadamard's bound)",
            Family::TwinPrime => "twin-prime set (weight (v-1)/2)",
            Family::TwinPrimeComplement => "its complement (weight (v+1)/2; attains Hadamard's bound)",
            Family::Singer => "ones of an m-sequence (weight (v+1)/2; attains Hadamard's bound)",
            Family::HallSextic => "Hall's sextic residues, complement form (weight (p+1)/2)",
            Family::ChowlaQuartic => "the nonzero fourth powers mod p (weight (p-1)/4)",
            Family::LehmerQuarticZero => "the nonzero fourth powers mod p and 0 (weight (p+3)/4)",
            Family::LehmerOctic => "the nonzero eighth powers mod p (weight (p-1)/8)",
            Family::LehmerOcticZero => "the nonzero eighth powers mod p and 0 (weight (p+7)/8)",
        }
    }

    /// Parse a family name.
    pub fn parse(s: &str) -> Option<Family> {
        ALL_FAMILIES.iter().copied().find(|f| f.name() == s)
    }

    /// The witnessing parameters if `n` meets the family's condition, else the condition.
    pub fn admissible(self, n: u64) -> Result<BTreeMap<String, u64>, ConditionError> {
        let fail = |c: &str| ConditionError {
            family: self,
            n,
            condition: c.to_string(),
        };
        match self {
            Family::Paley | Family::PaleyZero => {
                residue::paley_condition(n).ok_or_else(|| fail("n prime with n = 3 mod 4"))
            }
            Family::TwinPrime | Family::TwinPrimeComplement => {
                twin_prime::condition(n).ok_or_else(|| fail("n = p(p+2) with p and p+2 both prime"))
            }
            Family::Singer => singer::condition(n).ok_or_else(|| fail("n = 2^m - 1 with m >= 2 (m <= 40)")),
            Family::HallSextic => residue::hall_condition(n).ok_or_else(|| fail("n prime with n = 4x^2 + 27")),
            Family::ChowlaQuartic => {
                residue::chowla_condition(n).ok_or_else(|| fail("n prime with n = 4x^2 + 1, x odd"))
            }
            Family::LehmerQuarticZero => {
                residue::lehmer_quartic_condition(n).ok_or_else(|| fail("n prime with n = 4x^2 + 9, x odd"))
            }
            Family::LehmerOctic => {
                residue::octic_condition(n).ok_or_else(|| fail("n prime with n = 8a^2 + 1 = 64b^2 + 9, a and b odd"))
            }
            Family::LehmerOcticZero => residue::octic_zero_condition(n)
                .ok_or_else(|| fail("n prime with n = 8a^2 + 49 = 64b^2 + 441, a odd and b even")),
        }
    }

    /// The `(v, k, lambda)` the family promises at an admissible `n`.
    pub fn claimed_parameters(self, n: u64) -> (u64, u64, u64) {
        match self {
            Family::Paley | Family::TwinPrime => (n, (n - 1) / 2, (n - 3) / 4),
            Family::PaleyZero | Family::TwinPrimeComplement | Family::Singer | Family::HallSextic => {
                (n, (n + 1) / 2, (n + 1) / 4)
            }
            Family::ChowlaQuartic => (n, (n - 1) / 4, (n - 5) / 16),
            Family::LehmerQuarticZero => (n, (n + 3) / 4, (n + 3) / 16),
            Family::LehmerOctic => (n, (n - 1) / 8, (n - 9) / 64),
            Family::LehmerOcticZero => (n, (n + 7) / 8, (n + 7) / 64),
        }
    }

    /// Build the family's sequence at `n`, or say which condition `n` fails.
    pub fn construct(self, n: u64) -> Result<Construction, ConditionError> {
        let params = self.admissible(n)?;
        let seq = match self {
            Family::Paley => residue::paley(n, false),
            Family::PaleyZero => residue::paley(n, true),
            Family::TwinPrime => twin_prime::build(params["p"], false),
            Family::TwinPrimeComplement => twin_prime::build(params["p"], true),
            Family::Singer => singer::build(params["m"] as u32, params["polynomial"]),
            Family::HallSextic => residue::hall_sextic(n),
            Family::ChowlaQuartic => residue::power_residues(n, 4, false),
            Family::LehmerQuarticZero => residue::power_residues(n, 4, true),
            Family::LehmerOctic => residue::power_residues(n, 8, false),
            Family::LehmerOcticZero => residue::power_residues(n, 8, true),
        };
        Ok(Construction {
            family: self,
            n,
            params,
            claimed: self.claimed_parameters(n),
            seq,
        })
    }

    /// Every admissible `n < below`, in increasing order.
    pub fn admissible_below(self, below: u64) -> Vec<u64> {
        let candidates: Vec<u64> = match self {
            Family::Paley | Family::PaleyZero => crate::numtheory::primes_below(below)
                .into_iter()
                .filter(|p| p % 4 == 3)
                .collect(),
            Family::TwinPrime | Family::TwinPrimeComplement => twin_prime::all_below(below),
            Family::Singer => (2..=40u32).map(|m| (1u64 << m) - 1).filter(|&n| n < below).collect(),
            _ => residue::form_candidates(self, below),
        };
        candidates.into_iter().filter(|&n| self.admissible(n).is_ok()).collect()
    }
}
