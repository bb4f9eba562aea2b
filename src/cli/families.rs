//! `umbra families` and `umbra construct`.

use super::outln;
use super::{check_writable, print_json, CliError, Outcome};
use std::path::PathBuf;
use std::process::ExitCode;
use umbra::families::{Family, ALL_FAMILIES};

/// Largest `--below` accepted by `families`.
const MAX_BELOW: u64 = 100_000_000;

#[derive(clap::Args)]
pub struct Args {
    /// List admissible lengths below this bound.
    #[arg(long, default_value_t = 1000)]
    below: u64,
    /// Only this family (e.g. paley, singer, chowla-quartic).
    #[arg(long)]
    family: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Outcome {
    if a.below > MAX_BELOW {
        return Err(CliError::arg(
            "--below",
            format!(
                "{} is too large: at most {MAX_BELOW} (the prime sieve holds one byte per integer)",
                a.below
            ),
        ));
    }
    let fams: Vec<Family> = match &a.family {
        Some(s) => vec![Family::parse(s).ok_or_else(|| {
            CliError::arg(
                "--family",
                format!(
                    "unknown family {s:?}; known: {}",
                    ALL_FAMILIES.iter().map(|f| f.name()).collect::<Vec<_>>().join(", ")
                ),
            )
        })?],
        None => ALL_FAMILIES.to_vec(),
    };
    let listing: Vec<(Family, Vec<u64>)> = fams.iter().map(|&f| (f, f.admissible_below(a.below))).collect();
    if a.json {
        let m: std::collections::BTreeMap<&str, serde_json::Value> = listing
            .iter()
            .map(|(f, v)| (f.name(), serde_json::json!({"n": v, "ones": f.describe()})))
            .collect();
        return print_json(&m);
    }
    for (f, ns) in &listing {
        outln!("{:<22} {}", f.name(), f.describe());
        outln!("{:<22} {} lengths below {}: {:?}", "", ns.len(), a.below, ns);
    }
    outln!(
        "arrays (umbra construct): {}",
        umbra::families::arrays::ARRAY_FAMILIES.join(", ")
    );
    Ok(ExitCode::SUCCESS)
}

#[derive(clap::Args)]
pub struct ConstructArgs {
    /// Family name: a sequence family (see `umbra families`) or an array: mura (prime p = 1 mod
    /// 4), mura-2d (prime p), ura-2d (twin primes p, p + 2), xor or xnor (FAMILY:N,FAMILY:M).
    family: String,
    /// The length n, the prime p, or for xor/xnor the two factors, e.g. paley:7,singer:15.
    n: String,
    /// Write to this file: .npy (NumPy uint8), .png (picture), .csv, or text (space-separated
    /// rows); default: print.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print JSON with the provenance.
    #[arg(long)]
    json: bool,
}

/// Write a mask in the format its extension names; if the write fails the mask goes to
/// standard output so the work is not lost.
pub fn write_mask_any(path: &std::path::Path, mask: &umbra::mask::Mask) -> Result<(), CliError> {
    umbra::mask::write::write_mask(path, mask).map_err(|e| {
        let text = umbra::mask::write::encode(std::path::Path::new("mask.txt"), mask)
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .unwrap_or_default();
        super::out(&text);
        CliError::PrintedInstead {
            what: "mask",
            source: Box::new(umbra::api::ApiError::from(e)),
        }
    })
}

pub fn construct(a: ConstructArgs) -> Outcome {
    if let Some(p) = &a.out {
        check_writable("--out", p)?;
    }
    let c = umbra::api::mask::construct(&a.family, &a.n)?;
    let mask = umbra::mask::Mask::new(c.shape[0], c.shape[1], c.cells.clone())?;
    let desc = if c.claimed.is_some() {
        c.claim.clone()
    } else {
        format!("claimed: {}", c.claim)
    };
    if let Some(path) = a.out {
        write_mask_any(&path, &mask)?;
        let ones = mask.cells.iter().filter(|&&x| x == 1).count();
        eprintln!(
            "wrote {} ({} x {} cells, {ones} open, {}; check it with `umbra mask check {}`)",
            path.display(),
            mask.rows,
            mask.cols,
            desc,
            path.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    if a.json {
        return print_json(&c);
    }
    for row in mask.cells.chunks(mask.cols) {
        outln!(
            "{}",
            row.iter().map(|&b| if b == 1 { '1' } else { '0' }).collect::<String>()
        );
    }
    Ok(ExitCode::SUCCESS)
}
