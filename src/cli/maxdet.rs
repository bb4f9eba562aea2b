//! `umbra maxdet`: exhaustive search (sharded, checkpointed), merging, and greedy runs.

use super::outln;
use super::{fail, print_json};
use std::path::PathBuf;
use umbra::maxdet::checkpoint::merge;
use umbra::maxdet::{search, SearchOptions, SearchResult};

#[derive(clap::Subcommand)]
pub enum MaxdetCommand {
    /// Exhaustive maximal |det| of n x n {0,1} and {+-1} circulants.
    Search {
        /// Order n (2..=48; memory stays a few hundred MB, time grows like 2^n / n).
        #[arg(long)]
        n: usize,
        /// Run one piece of the work: K/N (e.g. 3/16); merge the outputs with `maxdet merge`.
        #[arg(long, default_value = "1/1")]
        shard: String,
        /// Checkpoint file: written atomically as the run goes, resumed from if present.
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        /// Write the result (JSON) here atomically.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Exhaustive maxima for a range of n, Fig 3-4 (greedy and random against the
    /// optimum and the bound) and Fig 3-5 (satellites), written to docs/.
    Table {
        /// Largest n searched exhaustively.
        #[arg(long, default_value_t = 30)]
        to: usize,
        /// Largest n for greedy and random rows.
        #[arg(long, default_value_t = 100)]
        greedy_to: usize,
        /// Greedy runs per n.
        #[arg(long, default_value_t = 40)]
        restarts: usize,
        /// Random rows per n.
        #[arg(long, default_value_t = 400)]
        random: usize,
        /// Largest n for the exact satellite count.
        #[arg(long, default_value_t = 22)]
        satellites_to: usize,
        /// Output directory.
        #[arg(long, default_value = "docs")]
        dir: PathBuf,
    },
    /// Merge shard outputs (JSON files written by `search --out`).
    Merge {
        /// Shard output files.
        files: Vec<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (a, b) = s
        .split_once('/')
        .ok_or_else(|| format!("--shard {s:?}: expected K/N, e.g. 2/8"))?;
    let (k, n): (usize, usize) = (
        a.trim()
            .parse()
            .map_err(|_| format!("--shard {s:?}: K is not a number"))?,
        b.trim()
            .parse()
            .map_err(|_| format!("--shard {s:?}: N is not a number"))?,
    );
    let most = umbra::maxdet::checkpoint::MAX_SHARDS;
    if n == 0 || k == 0 || k > n || n > most {
        return Err(format!(
            "--shard {s:?}: need 1 <= K <= N <= {most} (merge accepts no more shards)"
        ));
    }
    Ok((k, n))
}

fn show(r: &SearchResult) {
    outln!(
        "n = {}  shard {}/{}  chunks {}/{}  words {}  exact checks {}  {:.2} s  ({:.3e} words/s)",
        r.n,
        r.shard.0,
        r.shard.1,
        r.chunks_done,
        r.chunks,
        r.words,
        r.exact_checks,
        r.seconds,
        r.words as f64 / r.seconds.max(1e-9)
    );
    for (name, b) in [("{0,1}", &r.best01), ("{+-1}", &r.best_pm)] {
        match b {
            Some(b) => outln!(
                "{name:6} max |det| = {}  classes {}  weights {:?}  row {}",
                b.value,
                b.classes,
                b.weights,
                b.row.iter().map(|x| x.to_string()).collect::<String>()
            ),
            None => outln!("{name:6} every circulant in range is singular"),
        }
    }
    if !r.complete {
        outln!("INCOMPLETE: resume with the same --checkpoint");
    }
}

pub fn run(cmd: MaxdetCommand) -> i32 {
    match cmd {
        MaxdetCommand::Search {
            n,
            shard,
            checkpoint,
            out,
            json,
        } => {
            let shard = match parse_shard(&shard) {
                Ok(s) => s,
                Err(e) => return fail(e),
            };
            // Output paths are checked before the search, not found wanting after it.
            for (flag, p) in [("--out", &out), ("--checkpoint", &checkpoint)] {
                if let Some(p) = p {
                    if let Err(e) = umbra::io::check_writable(p) {
                        return fail(format!("{flag} {}: cannot be written: {e}", p.display()));
                    }
                }
            }
            let opts = SearchOptions {
                n,
                shard,
                checkpoint,
                ..SearchOptions::new(n)
            };
            let bar = super::progress::Progress::new(Some(0), "chunks");
            let progress = |done: usize, total: usize| bar.set(done as u64, Some(total as u64), "");
            let r = match search(&opts, &progress) {
                Ok(r) => r,
                Err(e) => return fail(e),
            };
            bar.finish();
            if let Some(path) = out {
                let text = match serde_json::to_string_pretty(&r) {
                    Ok(t) => t,
                    Err(e) => return fail(format!("cannot serialise the result: {e}")),
                };
                if let Err(e) = umbra::io::atomic_write(&path, text.as_bytes()) {
                    // The search is not lost: the result goes to standard output.
                    super::out(&format!("{text}\n"));
                    return fail(format!(
                        "cannot write {} (the result is printed above): {e}",
                        path.display()
                    ));
                }
            }
            if json {
                return print_json(&r);
            }
            show(&r);
            0
        }
        MaxdetCommand::Table {
            to,
            greedy_to,
            restarts,
            random,
            satellites_to,
            dir,
        } => table(to, greedy_to, restarts, random, satellites_to, &dir),
        MaxdetCommand::Merge { files, json } => {
            let mut parts = Vec::new();
            for f in &files {
                match umbra::maxdet::checkpoint::read_json::<SearchResult>(
                    f,
                    "shard output (umbra maxdet search --out)",
                ) {
                    Ok(r) => parts.push(r),
                    Err(e) => return fail(e),
                }
            }
            match merge(&parts) {
                Ok(r) if json => print_json(&r),
                Ok(r) => {
                    show(&r);
                    0
                }
                Err(e) => fail(e),
            }
        }
    }
}

fn table(to: usize, greedy_to: usize, restarts: usize, random: usize, sat_to: usize, dir: &std::path::Path) -> i32 {
    use std::fmt::Write;
    use umbra::maxdet::gap::gap_rows;
    use umbra::maxdet::satellites::{count_local_optima, fit_growth, SatelliteRow};
    use umbra::plot::{log_line_chart, Series};
    // Every fit needs at least three points: Fig 3-4 from n = 4, Fig 3-5 from n = 6.
    if !(2..=umbra::maxdet::exhaustive::MAX_N).contains(&to) || greedy_to < 6 || !(8..=26).contains(&sat_to) {
        return fail(format!(
            "--to {to}, --greedy-to {greedy_to}, --satellites-to {sat_to}: --to must be in 2..={}, --greedy-to at least 6 and --satellites-to in 8..=26 (a fit needs three points)",
            umbra::maxdet::exhaustive::MAX_N
        ));
    }
    for f in ["maxdet.md", "maxdet.json", "fig3-4.svg", "fig3-5.svg"] {
        if let Err(e) = umbra::io::check_writable(&dir.join(f)) {
            return fail(format!("--dir {}: cannot write {f}: {e}", dir.display()));
        }
    }
    if restarts == 0 || random == 0 {
        return fail(format!(
            "--restarts {restarts}, --random {random}: each must be at least 1 (a mean of no runs is undefined)"
        ));
    }
    // Each run is a greedy search; the table's means are over at most this many per n.
    const MAX_RUNS: usize = 1_000_000;
    if restarts > MAX_RUNS || random > MAX_RUNS {
        return fail(format!(
            "--restarts {restarts}, --random {random}: each must be at most {MAX_RUNS} (runs per n of the greedy and random rows)"
        ));
    }
    let command = format!(
        "umbra maxdet table --to {to} --greedy-to {greedy_to} --restarts {restarts} --random {random} --satellites-to {sat_to}"
    );
    let mut md =
        format!("# Maximal determinants of binary circulants\n\nGenerated by `{command}`; do not edit by hand.\n\n");
    md.push_str("| n | max det {0,1} | / bound (3.8) | classes | weights | max det {+-1} | certifying {0,1} row |\n|---|---|---|---|---|---|---|\n");
    let mut results = Vec::new();
    // Steps: one exhaustive search per n, then the greedy/random rows, then the satellites.
    let steps = (to.saturating_sub(1) + 2) as u64;
    let bar = super::progress::Progress::new(Some(steps), "table steps");
    for n in 2..=to {
        bar.set((n - 2) as u64, None, &format!("exhaustive n = {n}"));
        let r = match search(&SearchOptions::new(n), &|_, _| {}) {
            Ok(r) => r,
            Err(e) => return fail(e),
        };
        if let Some(b) = &r.best01 {
            let v: num_bigint::BigInt = b.value.parse().unwrap_or_default();
            let _ = writeln!(
                md,
                "| {n} | {} | {:.6} | {} | {:?} | {} | `{}` |",
                b.value,
                umbra::exact::hadamard::ratio_to_hadamard_01(&v, n as u64),
                b.classes,
                b.weights,
                r.best_pm.as_ref().map_or("0".into(), |x| x.value.clone()),
                b.row.iter().map(|x| x.to_string()).collect::<String>()
            );
        }
        results.push(r);
    }
    let ns: Vec<usize> = (4..=greedy_to).collect();
    bar.set(steps - 2, None, "greedy and random rows");
    let gaps = match gap_rows(&ns, to, restarts, random, 1) {
        Ok(g) => g,
        Err(e) => return fail(e),
    };
    md.push_str("\n## Fig 3-4: ratio to Hadamard's bound\n\n| n | optimum | greedy mean | greedy best | random mean |\n|---|---|---|---|---|\n");
    for g in &gaps {
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.5} |",
            g.n,
            g.optimum.map_or("-".into(), |o| format!("{o:.4}")),
            g.greedy_mean,
            g.greedy_best,
            g.random_mean
        );
    }
    bar.set(steps - 1, None, "satellite counts");
    let sats: Vec<SatelliteRow> = (6..=sat_to)
        .map(|n| {
            let f = (1u64 << n) as f64 / count_local_optima(n) as f64;
            SatelliteRow {
                n,
                satellites: f,
                interval: (f, f),
                exact: true,
            }
        })
        .collect();
    bar.finish();
    let (g, (lo, hi)) = fit_growth(&sats);
    md.push_str("\n## Fig 3-5: satellites per local optimum (exact counts over all 2^n rows)\n\n| n | satellites |\n|---|---|\n");
    for s in &sats {
        let _ = writeln!(md, "| {} | {:.3} |", s.n, s.satellites);
    }
    if !(g.is_finite() && lo.is_finite() && hi.is_finite()) {
        return fail(format!(
            "the satellite fit over n = 6..={sat_to} is not finite (g = {g})"
        ));
    }
    let _ = writeln!(md, "\nFit: satellites ~ g^n with g = {g:.4} (95% CI [{lo:.4}, {hi:.4}]). The cost of restarted greedy search is measured directly (runs until the exact optimum) by the catalogue's `satellites` claim: `docs/verdicts.md`.");
    let fig34 = log_line_chart(
        "Fig 3-4: |det| / Hadamard bound",
        "n",
        "ratio",
        &[
            Series {
                colour: Some(0),
                dashed: true,
                ..Series::new(
                    "greedy (mean)",
                    gaps.iter().map(|g| (g.n as f64, g.greedy_mean)).collect(),
                )
            },
            Series {
                colour: Some(0),
                ..Series::new(
                    "greedy (best)",
                    gaps.iter().map(|g| (g.n as f64, g.greedy_best)).collect(),
                )
            },
            Series {
                colour: Some(1),
                ..Series::new(
                    "random (mean)",
                    gaps.iter().map(|g| (g.n as f64, g.random_mean)).collect(),
                )
            },
            Series {
                colour: Some(3),
                ..Series::new(
                    "exhaustive optimum",
                    gaps.iter().filter_map(|g| g.optimum.map(|o| (g.n as f64, o))).collect(),
                )
            },
        ],
    );
    let fig35 = log_line_chart(
        "Fig 3-5: satellites per local optimum",
        "n",
        "satellites",
        &[
            Series {
                colour: Some(0),
                ..Series::new("exact count", sats.iter().map(|s| (s.n as f64, s.satellites)).collect())
            },
            Series {
                colour: Some(0),
                dashed: true,
                error: None,
                name: format!("fit {g:.3}^n"),
                points: sats
                    .iter()
                    .map(|s| {
                        (
                            s.n as f64,
                            (sats[0].satellites.ln() + (s.n - sats[0].n) as f64 * g.ln()).exp(),
                        )
                    })
                    .collect(),
            },
        ],
    );
    let json = serde_json::json!({"command": command, "maxima": results, "fig3_4": gaps, "fig3_5": sats, "growth": {"g": g, "ci": [lo, hi]}});
    let files: Vec<(String, Vec<u8>)> = vec![
        ("maxdet.md".into(), md.into_bytes()),
        (
            "maxdet.json".into(),
            serde_json::to_string_pretty(&json).unwrap_or_default().into_bytes(),
        ),
    ];
    let mut files = files;
    match (fig34, fig35) {
        (Ok(a), Ok(b)) => {
            files.push(("fig3-4.svg".into(), a.into_bytes()));
            files.push(("fig3-5.svg".into(), b.into_bytes()));
        }
        (Err(e), _) | (_, Err(e)) => return fail(format!("cannot draw the figures: {e}")),
    }
    for (name, bytes) in files {
        let path = dir.join(&name);
        if let Err(e) = umbra::io::atomic_write(&path, &bytes) {
            return fail(format!("cannot write {}: {e}", path.display()));
        }
        eprintln!("wrote {}", path.display());
    }
    0
}
