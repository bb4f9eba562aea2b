//! `umbra verify`: run the claims catalog.

use super::{fail, print_json};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use umbra::claims::{default_catalog_dir, load_catalog, report, runner, ClaimError};

#[derive(clap::Args)]
pub struct Args {
    /// Tier: quick (CI, under a minute) or full (heavy ranges).
    #[arg(long, default_value = "quick", value_parser = ["quick", "full"])]
    tier: String,
    /// Run only these claims (repeatable).
    #[arg(long)]
    only: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Catalog directory (default: theorems/ of the crate).
    #[arg(long)]
    catalog: Option<PathBuf>,
    /// Where to write the Markdown verdicts (default docs/verdicts.md for the quick tier,
    /// docs/verdicts-full.md for the full tier); `-` to skip writing.
    #[arg(long)]
    out: Option<String>,
}

pub fn run(a: Args) -> i32 {
    let dir = a.catalog.unwrap_or_else(default_catalog_dir);
    let mut claims = match load_catalog(&dir) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    if !a.only.is_empty() {
        if let Some(bad) = a.only.iter().find(|id| !claims.iter().any(|c| &c.id == *id)) {
            return fail(ClaimError::UnknownClaim(bad.clone()));
        }
        claims.retain(|c| a.only.contains(&c.id));
    }
    let bar = if std::io::stderr().is_terminal() && !a.json {
        let b = ProgressBar::new(claims.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} claims {elapsed} {msg}")
                .unwrap_or(ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let progress = |r: &runner::ClaimResult| {
        if let Some(b) = &bar {
            b.set_message(r.id.clone());
            b.inc(1);
        }
    };
    let results = match runner::run_claims(&claims, &a.tier, &progress) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let default_out = if a.tier == "quick" {
        "docs/verdicts.md"
    } else {
        "docs/verdicts-full.md"
    };
    let out = a.out.unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join(default_out)
            .display()
            .to_string()
    });
    if out != "-" && a.only.is_empty() {
        if let Err(e) = umbra::io::atomic_write(
            std::path::Path::new(&out),
            report::markdown(&results, &a.tier).as_bytes(),
        ) {
            return fail(format!("cannot write {out}: {e}"));
        }
    }
    let regressions: Vec<&str> = results.iter().filter(|r| r.regression).map(|r| r.id.as_str()).collect();
    let code = if a.json {
        print_json(&results)
    } else {
        print!("{}", report::table(&results));
        0
    };
    if !regressions.is_empty() {
        eprintln!(
            "error: computed verdicts differ from the expected ones for: {}",
            regressions.join(", ")
        );
        return 1;
    }
    code
}
