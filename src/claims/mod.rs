//! The claims catalog: one TOML file per claim of the seed in `theorems/`, run
//! by `umbra verify` against the checker it names. A verdict is always the
//! result of running a checker; a claim file may record the verdict the project
//! expects, so that a change of verdict is caught as a regression.

pub mod checks;
pub mod params;
pub mod registry;
pub mod report;
pub mod runner;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The five verdicts of the catalog.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Proved exactly over the stated range, or matched to a stated tolerance.
    Holds,
    /// True once a constant, condition or wording is fixed (the outcome says which).
    HoldsCorrected,
    /// A counterexample is shown.
    Refuted,
    /// An empirical or conjectural claim that the evidence backs.
    Supported,
    /// Not yet checkable, with the reason.
    Open,
}

impl Verdict {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::HoldsCorrected => "holds-corrected",
            Verdict::Refuted => "refuted",
            Verdict::Supported => "supported",
            Verdict::Open => "open",
        }
    }
}

/// How a claim is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Integer arithmetic.
    Exact,
    /// Enumeration of every case in a range.
    Exhaustive,
    /// Limits as n grows.
    Asymptotic,
    /// Sampling with confidence intervals.
    MonteCarlo,
    /// Measured behaviour with no proof.
    Empirical,
}

/// One claim file of `theorems/`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Identifier; equals the file stem.
    pub id: String,
    /// Seed section (e.g. `3.2.2`).
    pub section: String,
    /// A short title.
    pub title: String,
    /// The claim, in the project's words.
    pub statement: String,
    /// How it is checked.
    pub kind: Kind,
    /// The checker's registered name (see [`registry`]).
    pub checker: String,
    /// The verdict the project expects; a different computed verdict is a regression.
    pub expected: Option<Verdict>,
    /// Parameters per tier (`quick`, `full`), passed to the checker.
    pub tiers: BTreeMap<String, toml::Table>,
}

/// What a checker found.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// One-sentence summary of what was computed.
    pub summary: String,
    /// For `holds-corrected`: the correction; for `refuted`: the counterexample.
    pub correction: Option<String>,
    /// Lines of evidence (numbers, ranges).
    pub evidence: Vec<String>,
}

impl Outcome {
    /// A new outcome with no evidence lines yet.
    pub fn new(verdict: Verdict, summary: impl Into<String>) -> Self {
        Outcome {
            verdict,
            summary: summary.into(),
            correction: None,
            evidence: Vec::new(),
        }
    }

    /// Attach a correction or counterexample.
    pub fn with_correction(mut self, c: impl Into<String>) -> Self {
        self.correction = Some(c.into());
        self
    }

    /// Attach evidence lines.
    pub fn with_evidence(mut self, e: Vec<String>) -> Self {
        self.evidence = e;
        self
    }
}

/// Errors loading the catalog or running a checker.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ClaimError {
    /// A file could not be read.
    Io(String),
    /// A claim file is malformed.
    Parse {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// The file's `id` differs from its name.
    IdMismatch {
        /// The file.
        file: String,
        /// The id it declares.
        id: String,
    },
    /// A checker parameter is missing or has the wrong type.
    Param {
        /// The parameter.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// `--only` named no claim.
    UnknownClaim(String),
    /// The tier is not in the claim file.
    UnknownTier {
        /// The claim.
        claim: String,
        /// The tier asked for.
        tier: String,
    },
    /// A checker failed internally.
    Check(String),
}

impl std::fmt::Display for ClaimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(s) => write!(f, "{s}"),
            Self::Parse { file, message } => write!(f, "{file}: {message}"),
            Self::IdMismatch { file, id } => write!(f, "{file}: id {id:?} must equal the file name"),
            Self::Param { key, message } => write!(f, "parameter {key:?}: {message}"),
            Self::UnknownClaim(id) => write!(f, "no claim with id {id:?} in the catalog (see theorems/*.toml)"),
            Self::UnknownTier { claim, tier } => {
                write!(
                    f,
                    "claim {claim} has no [tiers.{tier}] table (tiers are quick and full)"
                )
            }
            Self::Check(s) => write!(f, "checker failed: {s}"),
        }
    }
}

impl std::error::Error for ClaimError {}

/// The default catalog directory: `theorems/` at the crate root.
pub fn default_catalog_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("theorems")
}

/// Load every `*.toml` claim in `dir`, sorted by id.
pub fn load_catalog(dir: &Path) -> Result<Vec<Claim>, ClaimError> {
    let entries = std::fs::read_dir(dir).map_err(|e| ClaimError::Io(format!("cannot read {}: {e}", dir.display())))?;
    let mut claims = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| ClaimError::Io(e.to_string()))?.path();
        if path.extension().and_then(|s| s.to_str()) != Some("toml") {
            continue;
        }
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| ClaimError::Io(format!("cannot read {file}: {e}")))?;
        let claim: Claim = toml::from_str(&text).map_err(|e| ClaimError::Parse {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if claim.id != stem {
            return Err(ClaimError::IdMismatch { file, id: claim.id });
        }
        claims.push(claim);
    }
    claims.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(claims)
}
