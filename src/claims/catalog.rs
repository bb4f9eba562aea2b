//! Claim files: their schema, loading, validation, and the expansion of a claim into the
//! readings its checker runs under (`docs/conventions.md`, "Claim files").

use super::{ClaimError, Kind, Verdict};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The largest claim file accepted, in bytes (the largest today is under 4 KiB).
pub const MAX_CLAIM_FILE_BYTES: u64 = 1 << 20;

/// One claim file of `theorems/`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// Identifier; equals the file stem.
    pub id: String,
    /// Thesis section (e.g. `3.2.2`).
    pub section: String,
    /// A short title.
    pub title: String,
    /// The claim, in the project's words.
    pub statement: String,
    /// How it is checked.
    pub kind: Kind,
    /// The checker's registered name (see [`super::registry`]).
    pub checker: String,
    /// How the checker decides, in prose: the method and the derivations it relies on.
    /// Findings never live here; they are computed.
    #[serde(default)]
    pub method: String,
    /// The verdict the project expects; a different computed verdict is a regression.
    pub expected: Option<Expected>,
    /// The thesis' constants and the thresholds that decide the verdict, each with its reason.
    #[serde(default)]
    pub params: BTreeMap<String, Declared>,
    /// The modelling choices the thesis leaves open.
    #[serde(default)]
    pub readings: Vec<ReadingAxis>,
    /// Ranges per tier (`quick`, `full`), passed to the checker.
    pub tiers: BTreeMap<String, toml::Table>,
}

/// The expected verdict: one for the claim, or one per reading (by reading name).
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
#[serde(untagged)]
pub enum Expected {
    /// The combined verdict.
    All(Verdict),
    /// The verdict of each reading.
    PerReading(BTreeMap<String, Verdict>),
}

/// The verdict words a claim file may use.
const VERDICT_WORDS: &str = "holds, holds-corrected, refuted, supported, open, depends-on-reading";

impl<'de> Deserialize<'de> for Expected {
    /// A verdict word or a table from reading name to verdict word; anything else is refused
    /// naming the accepted words (an untagged enum's message names none).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let word = |v: &toml::Value| -> Result<Verdict, D::Error> {
            v.as_str()
                .and_then(|w| Verdict::deserialize(toml::Value::String(w.to_string())).ok())
                .ok_or_else(|| D::Error::custom(format!("expected: {v} is not a verdict; one of {VERDICT_WORDS}")))
        };
        match toml::Value::deserialize(d)? {
            v @ toml::Value::String(_) => word(&v).map(Expected::All),
            toml::Value::Table(t) => t
                .iter()
                .map(|(k, v)| word(v).map(|w| (k.clone(), w)))
                .collect::<Result<_, _>>()
                .map(Expected::PerReading),
            other => Err(D::Error::custom(format!(
                "expected: a {} is not accepted; give a verdict ({VERDICT_WORDS}) or a table from reading name to verdict",
                other.type_str()
            ))),
        }
    }
}

/// A declared constant or threshold: its value and why it has that value.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Declared {
    /// The value handed to the checker.
    pub value: toml::Value,
    /// One line: where the value comes from (a thesis section, a standard, a measurement).
    pub why: String,
}

/// Whether the thesis' text fixes the setting of a reading axis or leaves it open
/// (`docs/conventions.md`, "Readings: stated and open axes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxisStatus {
    /// The text states the setting: the primary option decides the verdict and the other
    /// options are a sensitivity row, never the verdict.
    Stated,
    /// The text allows every option: if they disagree, the claim depends on the reading.
    Open,
}

impl AxisStatus {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            AxisStatus::Stated => "stated",
            AxisStatus::Open => "open",
        }
    }
}

/// One modelling choice of a claim and its options.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReadingAxis {
    /// Short name of the choice (e.g. `shot noise`).
    pub axis: String,
    /// The question the choice answers.
    pub question: String,
    /// Whether the thesis' text states the setting or leaves it open.
    pub status: AxisStatus,
    /// The thesis lines (of the thesis text's line numbering) that state the setting, or that
    /// leave it open, with a few words of what they say.
    pub lines: String,
    /// The options; exactly one is primary.
    pub options: Vec<ReadingOption>,
}

/// One option of a reading axis.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReadingOption {
    /// Name shown in the report (e.g. `J = 0`).
    pub name: String,
    /// Whether this is the thesis' own stated setting.
    #[serde(default)]
    pub primary: bool,
    /// Why this option is a fair reading of the text (on a stated axis: why the alternative
    /// is worth a sensitivity row).
    pub why: String,
    /// The thesis lines that allow this option; required for every option of an open axis.
    #[serde(default)]
    pub lines: Option<String>,
    /// The checker parameters this option sets.
    pub set: toml::Table,
}

/// One combination of reading options, with the parameters it sets.
#[derive(Debug, Clone, Serialize)]
pub struct Reading {
    /// The option names joined (`J = 0; total`), or `as stated` for a claim with no readings.
    pub name: String,
    /// Whether every option is the primary one.
    pub primary: bool,
    /// The axes on which this reading takes a non-primary option.
    pub departures: Vec<Departure>,
    /// The parameters the options set.
    #[serde(skip)]
    pub set: toml::Table,
}

/// A reading's non-primary choice on one axis.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Departure {
    /// The axis.
    pub axis: String,
    /// The option taken.
    pub option: String,
    /// Whether the thesis states the axis or leaves it open.
    pub status: AxisStatus,
    /// The thesis lines cited for the axis.
    pub lines: String,
}

impl Reading {
    /// Whether the reading keeps every stated axis at the thesis' setting, so that it may
    /// decide a verdict (departures on open axes only).
    pub fn admissible(&self) -> bool {
        self.departures.iter().all(|d| d.status == AxisStatus::Open)
    }
}

/// The name of the single reading of a claim that declares none.
pub const AS_STATED: &str = "as stated";

impl Claim {
    /// Every combination of reading options, the primary one first.
    pub fn readings(&self) -> Vec<Reading> {
        let mut out = vec![Reading {
            name: String::new(),
            primary: true,
            departures: Vec::new(),
            set: toml::Table::new(),
        }];
        for axis in &self.readings {
            let mut next = Vec::new();
            // Primary option first so that the all-primary combination stays first.
            let mut opts: Vec<&ReadingOption> = axis.options.iter().collect();
            opts.sort_by_key(|o| !o.primary);
            for r in &out {
                for o in &opts {
                    let mut set = r.set.clone();
                    set.extend(o.set.clone());
                    let name = if r.name.is_empty() {
                        o.name.clone()
                    } else {
                        format!("{}; {}", r.name, o.name)
                    };
                    let mut departures = r.departures.clone();
                    if !o.primary {
                        departures.push(Departure {
                            axis: axis.axis.clone(),
                            option: o.name.clone(),
                            status: axis.status,
                            lines: axis.lines.clone(),
                        });
                    }
                    next.push(Reading {
                        name,
                        primary: r.primary && o.primary,
                        departures,
                        set,
                    });
                }
            }
            out = next;
        }
        if self.readings.is_empty() {
            out[0].name = AS_STATED.into();
        }
        out
    }

    /// The parameter table a checker receives under `reading` on `tier`: the declared values,
    /// then the tier's ranges, then the reading's settings. A key may be given only once.
    pub fn parameters(&self, tier: &str, reading: &Reading) -> Result<toml::Table, ClaimError> {
        let tier_table = self
            .tiers
            .get(tier)
            .ok_or_else(|| self.bad(format!("has no [tiers.{tier}] table (tiers are quick and full)")))?;
        let mut t: toml::Table = self.params.iter().map(|(k, d)| (k.clone(), d.value.clone())).collect();
        for (k, v) in tier_table.iter().chain(reading.set.iter()) {
            if t.insert(k.clone(), v.clone()).is_some() {
                return Err(self.bad(format!(
                    "parameter {k:?} is given twice (in [params], [tiers.{tier}] or a reading): give it in one place"
                )));
            }
        }
        Ok(t)
    }

    fn bad(&self, message: String) -> ClaimError {
        ClaimError::Parse {
            file: format!("{}.toml", self.id),
            message,
        }
    }

    /// Structural checks that serde cannot express: one primary option per axis, the same keys
    /// set by every option of an axis, distinct names, and an expected table naming readings
    /// that exist.
    pub fn validate(&self) -> Result<(), ClaimError> {
        for d in self.params.values() {
            if d.why.trim().is_empty() {
                return Err(self.bad("every [params] entry needs a non-empty why".into()));
            }
        }
        for axis in &self.readings {
            if axis.lines.trim().is_empty() {
                return Err(self.bad(format!(
                    "reading {:?} needs lines: the thesis lines that state its setting (status = \"stated\") or leave it open (status = \"open\")",
                    axis.axis
                )));
            }
            if axis.status == AxisStatus::Open {
                if let Some(o) = axis
                    .options
                    .iter()
                    .find(|o| o.lines.as_deref().is_none_or(|l| l.trim().is_empty()))
                {
                    return Err(self.bad(format!(
                        "option {:?} of the open reading {:?} needs lines: the thesis lines that allow it",
                        o.name, axis.axis
                    )));
                }
            }
            let primaries = axis.options.iter().filter(|o| o.primary).count();
            if primaries != 1 {
                return Err(self.bad(format!(
                    "reading {:?} has {primaries} primary options: mark exactly one (the thesis' own setting) with primary = true",
                    axis.axis
                )));
            }
            if axis.options.len() < 2 {
                return Err(self.bad(format!(
                    "reading {:?} needs at least two options (a choice with one option is a [params] entry)",
                    axis.axis
                )));
            }
            let keys: Vec<Vec<&String>> = axis.options.iter().map(|o| o.set.keys().collect()).collect();
            if keys.iter().any(|k| *k != keys[0]) || keys[0].is_empty() {
                return Err(self.bad(format!(
                    "every option of reading {:?} must set the same non-empty list of keys",
                    axis.axis
                )));
            }
            let mut names: Vec<&str> = axis.options.iter().map(|o| o.name.as_str()).collect();
            names.sort_unstable();
            if names.windows(2).any(|w| w[0] == w[1]) {
                return Err(self.bad(format!("reading {:?} repeats an option name", axis.axis)));
            }
        }
        if let Some(Expected::PerReading(map)) = &self.expected {
            let names: Vec<String> = self.readings().into_iter().map(|r| r.name).collect();
            for k in map.keys() {
                if !names.contains(k) {
                    return Err(self.bad(format!("expected names reading {k:?}, which is not one of {names:?}")));
                }
            }
            for n in &names {
                if !map.contains_key(n) {
                    return Err(self.bad(format!("expected gives no verdict for reading {n:?}")));
                }
            }
        }
        for tier in ["quick", "full"] {
            if !self.tiers.contains_key(tier) {
                return Err(self.bad(format!("needs a [tiers.{tier}] table")));
            }
        }
        Ok(())
    }
}

/// The catalogue directory a run uses when none is given: `theorems/` in the current directory.
pub fn default_catalog_dir() -> PathBuf {
    PathBuf::from("theorems")
}

/// Load every `*.toml` claim in `dir`, validated, sorted by id. An empty directory is an error.
pub fn load_catalog(dir: &Path) -> Result<Vec<Claim>, ClaimError> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        ClaimError::Io(format!(
            "cannot read the catalogue {}: {e} (run from the repository root or name the catalogue directory: --catalog DIR, catalog= in Python)",
            dir.display()
        ))
    })?;
    let mut claims = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| ClaimError::Io(e.to_string()))?.path();
        if path.extension().and_then(|s| s.to_str()) != Some("toml") {
            continue;
        }
        let file = path.display().to_string();
        let bytes = crate::io::read_limited(&path, MAX_CLAIM_FILE_BYTES).map_err(|e| ClaimError::Parse {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let text = String::from_utf8(bytes).map_err(|_| ClaimError::Parse {
            file: file.clone(),
            message: "is not UTF-8 text".into(),
        })?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        claims.push(parse_claim(&file, stem, &text)?);
    }
    if claims.is_empty() {
        return Err(ClaimError::Empty(dir.display().to_string()));
    }
    claims.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(claims)
}

/// Parse and validate one claim file's `text`; `file` names it in errors and its id must equal
/// `stem` (the file name without `.toml`).
pub fn parse_claim(file: &str, stem: &str, text: &str) -> Result<Claim, ClaimError> {
    let claim: Claim = toml::from_str(text).map_err(|e| ClaimError::Parse {
        file: file.to_string(),
        message: crate::display::clip_lines(&e.to_string()),
    })?;
    if claim.id != stem {
        return Err(ClaimError::Parse {
            file: file.to_string(),
            message: format!("id {:?} must equal the file name", claim.id),
        });
    }
    claim.validate()?;
    Ok(claim)
}

/// A catalogue from `(file stem, text)` pairs (claim files compiled into a program), validated
/// and sorted by id like [`load_catalog`].
pub fn catalog_from_texts(files: &[(&str, &str)]) -> Result<Vec<Claim>, ClaimError> {
    let mut claims = files
        .iter()
        .map(|(stem, text)| parse_claim(&format!("theorems/{stem}.toml"), stem, text))
        .collect::<Result<Vec<_>, _>>()?;
    if claims.is_empty() {
        return Err(ClaimError::Empty("(compiled-in catalogue)".into()));
    }
    claims.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(claims)
}
