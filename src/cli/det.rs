//! `umbra det`: exact determinant of a circulant by a chosen or automatic method.

use super::outln;
use super::{print_json, CliError, Outcome};
use std::process::ExitCode;
use std::time::Instant;
use umbra::mask::report::summarise_det;

#[derive(clap::Args)]
pub struct Args {
    /// Integer first row, comma separated (e.g. 1,1,0,1,0,0,0 or 1,-1,1).
    #[arg(long, conflicts_with = "family", allow_hyphen_values = true)]
    row: Option<String>,
    /// Use a family's sequence instead (with --n).
    #[arg(long, requires = "n")]
    family: Option<String>,
    /// Length for --family.
    #[arg(long)]
    n: Option<u64>,
    /// Method: auto, bareiss, multimodular or closed-form.
    #[arg(long, default_value = "auto", value_parser = ["auto", "bareiss", "multimodular", "closed-form"])]
    method: String,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Print every digit.
    #[arg(long)]
    full: bool,
}

/// Longest row accepted (memory for the NTT tables).
const MAX_ROW: u64 = 1 << 22;

pub fn run(a: Args) -> Outcome {
    let row: Vec<i64> = match (&a.row, &a.family) {
        (Some(r), _) => {
            let parsed: Result<Vec<i64>, _> = r.split(',').map(|t| t.trim().parse::<i64>()).collect();
            match parsed {
                Ok(v) if !v.is_empty() => v,
                Ok(_) => return Err(CliError::arg("--row", "is empty: give integers separated by commas")),
                Err(e) => {
                    return Err(CliError::arg(
                        "--row",
                        format!("{r:?}: every entry must be an integer ({e})"),
                    ))
                }
            }
        }
        (None, Some(f)) => {
            let seq = umbra::api::mask::family_row(f, a.n.unwrap_or(0), MAX_ROW)?;
            seq.iter().map(|&x| x as i64).collect()
        }
        (None, None) => {
            return Err(CliError::arg(
                "--row",
                "missing: give --row 1,1,0,1 or --family paley-zero --n 499",
            ))
        }
    };
    let t = Instant::now();
    // Progress shows only on the multimodular route, the one that can take long.
    let bar = super::progress::Progress::new(Some(0), "primes");
    let result = umbra::api::mask::det(&row, &a.method, &|k, t| bar.set(k as u64, Some(t as u64), ""));
    bar.finish();
    let secs = t.elapsed().as_secs_f64();
    let (d, m) = result?;
    {
        {
            let s = summarise_det(&d, m, a.full);
            if a.json {
                return print_json(&serde_json::json!({"n": row.len(), "seconds": secs, "det": s}));
            }
            let shown = s.value.clone().unwrap_or_else(|| {
                format!(
                    "{}{}... ({} digits)",
                    if s.sign < 0 { "-" } else { "" },
                    s.leading_digits,
                    s.digits
                )
            });
            outln!("det = {shown}\nmethod {}, n = {}, {secs:.3} s", m.name(), row.len());
            Ok(ExitCode::SUCCESS)
        }
    }
}
