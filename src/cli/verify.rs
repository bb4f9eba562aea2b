//! `umbra verify`: run the claims catalogue.

use super::{fail, print_json};
use std::path::{Path, PathBuf};
use umbra::claims::{default_catalog_dir, load_catalog, report, runner};

#[derive(clap::Args)]
pub struct Args {
    /// Tier: quick (CI, under a minute) or full (heavy ranges).
    #[arg(long, default_value = "quick", value_parser = ["quick", "full"])]
    tier: String,
    /// Run only these claims (repeatable); nothing is written then.
    #[arg(long)]
    only: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Catalogue directory (default: theorems/ in the current directory).
    #[arg(long)]
    catalog: Option<PathBuf>,
    /// Where to write the Markdown verdicts (default: docs/verdicts.md beside the catalogue for
    /// the quick tier, docs/verdicts-full.md for the full tier); `-` to skip writing.
    #[arg(long)]
    out: Option<String>,
}

/// The default verdict page of `tier` for the catalogue in `dir`: `docs/` beside it.
fn default_out(dir: &Path, tier: &str) -> PathBuf {
    dir.parent()
        .unwrap_or(Path::new(""))
        .join("docs")
        .join(if tier == "quick" {
            "verdicts.md"
        } else {
            "verdicts-full.md"
        })
}

pub fn run(a: Args) -> i32 {
    let dir = a.catalog.unwrap_or_else(default_catalog_dir);
    let mut claims = match load_catalog(&dir) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    if let Err(e) = umbra::api::claims::select(&mut claims, &a.only) {
        return fail(e);
    }
    // Bad claim files are bad input: refuse them before computing anything.
    if let Err(e) = runner::validate(&claims, &a.tier) {
        return fail(e);
    }
    let out = match a.out.as_deref() {
        Some("-") => None,
        Some(p) => Some(PathBuf::from(p)),
        None if a.only.is_empty() => Some(default_out(&dir, &a.tier)),
        None => None,
    };
    if let Some(p) = &out {
        if let Err(e) = umbra::io::check_writable(p) {
            return fail(format!("cannot write {}: {e}", p.display()));
        }
    }
    let bar = super::progress::Progress::new(Some(0), "checker runs");
    let progress = |done: usize, total: usize, id: &str| bar.set(done as u64, Some(total as u64), id);
    let results = match umbra::api::claims::verify(claims.clone(), &[], &a.tier, &progress) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    bar.finish();
    let code = if a.json {
        print_json(&results)
    } else {
        super::out(&report::table(&results))
    };
    if code != 0 {
        return code;
    }
    eprintln!(
        "catalogue: {} ({} claims, {} tier)",
        dir.display(),
        claims.len(),
        a.tier
    );
    if let Some(p) = &out {
        if let Err(e) = umbra::io::atomic_write(p, report::markdown(&results, &a.tier).as_bytes()) {
            return fail(format!("cannot write {}: {e}", p.display()));
        }
        eprintln!("wrote {}", p.display());
    }
    let regressions: Vec<&str> = results.iter().filter(|r| r.regression).map(|r| r.id.as_str()).collect();
    if !regressions.is_empty() {
        eprintln!(
            "error: computed verdicts differ from the expected ones for: {}",
            regressions.join(", ")
        );
        return 1;
    }
    0
}
