//! `umbra families` and `umbra construct`.

use super::outln;
use super::{fail, print_json};
use std::path::PathBuf;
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

fn parse_family(s: &str) -> Result<Family, String> {
    Family::parse(s).ok_or_else(|| {
        format!(
            "unknown family {s:?}; known: {}",
            ALL_FAMILIES.iter().map(|f| f.name()).collect::<Vec<_>>().join(", ")
        )
    })
}

pub fn run(a: Args) -> i32 {
    if a.below > MAX_BELOW {
        return fail(format!(
            "--below {} is too large: at most {MAX_BELOW} (the prime sieve holds one byte per integer)",
            a.below
        ));
    }
    let fams: Vec<Family> = match &a.family {
        Some(s) => match parse_family(s) {
            Ok(f) => vec![f],
            Err(e) => return fail(e),
        },
        None => ALL_FAMILIES.to_vec(),
    };
    let listing: Vec<(Family, Vec<u64>)> = fams.iter().map(|&f| (f, f.admissible_below(a.below))).collect();
    if a.json {
        let m: std::collections::BTreeMap<&str, &Vec<u64>> = listing.iter().map(|(f, v)| (f.name(), v)).collect();
        return print_json(&m);
    }
    for (f, ns) in &listing {
        outln!("{:<22} {:>5} below {}: {:?}", f.name(), ns.len(), a.below, ns);
    }
    0
}

#[derive(clap::Args)]
pub struct ConstructArgs {
    /// Family name.
    family: String,
    /// Length n.
    n: u64,
    /// Write to this file (.npy for NumPy, anything else for text); default: print.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print JSON with the provenance.
    #[arg(long)]
    json: bool,
}

/// Largest length `construct` builds (the sequence is held in memory).
const MAX_CONSTRUCT: u64 = 1 << 26;

pub fn construct(a: ConstructArgs) -> i32 {
    if let Some(p) = &a.out {
        if let Err(e) = umbra::io::check_writable(p) {
            return fail(format!("--out {}: cannot be written: {e}", p.display()));
        }
    }
    let f = match parse_family(&a.family) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    if a.n > MAX_CONSTRUCT {
        return fail(format!(
            "n = {} is too large; at most {MAX_CONSTRUCT} cells are built",
            a.n
        ));
    }
    let c = match f.construct(a.n) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    if let Some(path) = a.out {
        if let Err(e) = super::mask::write_mask_file(&path, &c.seq) {
            return fail(e);
        }
        eprintln!(
            "wrote {} ({} cells, {} ones, claimed {:?})",
            path.display(),
            c.n,
            c.claimed.1,
            c.claimed
        );
        return 0;
    }
    if a.json {
        return print_json(&c);
    }
    outln!(
        "{}",
        c.seq
            .iter()
            .map(|&b| if b == 1 { '1' } else { '0' })
            .collect::<String>()
    );
    0
}
