//! `umbra maxdet`: exhaustive search (sharded, checkpointed), merging, and greedy runs.

use super::{fail, print_json};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use umbra::maxdet::checkpoint::merge;
use umbra::maxdet::{search, SearchOptions, SearchResult};

#[derive(clap::Subcommand)]
pub enum MaxdetCommand {
    /// Exhaustive maximal |det| of n x n {0,1} and {+-1} circulants.
    Search {
        /// Order n (2..=48).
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
    if n == 0 || k == 0 || k > n {
        return Err(format!("--shard {s:?}: need 1 <= K <= N"));
    }
    Ok((k, n))
}

fn show(r: &SearchResult) {
    println!(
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
            Some(b) => println!(
                "{name:6} max |det| = {}  classes {}  weights {:?}  row {}",
                b.value,
                b.classes,
                b.weights,
                b.row.iter().map(|x| x.to_string()).collect::<String>()
            ),
            None => println!("{name:6} every circulant in range is singular"),
        }
    }
    if !r.complete {
        println!("INCOMPLETE: resume with the same --checkpoint");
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
            let opts = SearchOptions {
                n,
                shard,
                checkpoint,
                ..SearchOptions::new(n)
            };
            let bar = (std::io::stderr().is_terminal() && !json).then(|| {
                let b = ProgressBar::new(0);
                b.set_style(
                    ProgressStyle::with_template("{bar:30} {pos}/{len} chunks  {per_sec}  eta {eta}")
                        .unwrap_or(ProgressStyle::default_bar()),
                );
                b
            });
            let progress = |done: usize, total: usize| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            };
            let r = match search(&opts, &progress) {
                Ok(r) => r,
                Err(e) => return fail(e),
            };
            if let Some(b) = bar {
                b.finish_and_clear();
            }
            if let Some(path) = out {
                let text = serde_json::to_string_pretty(&r).unwrap_or_default();
                if let Err(e) = umbra::io::atomic_write(&path, text.as_bytes()) {
                    return fail(format!("cannot write {}: {e}", path.display()));
                }
            }
            if json {
                return print_json(&r);
            }
            show(&r);
            0
        }
        MaxdetCommand::Merge { files, json } => {
            let mut parts = Vec::new();
            for f in &files {
                let text = match std::fs::read_to_string(f) {
                    Ok(t) => t,
                    Err(e) => return fail(format!("cannot read {}: {e}", f.display())),
                };
                match serde_json::from_str::<SearchResult>(&text) {
                    Ok(r) => parts.push(r),
                    Err(e) => {
                        return fail(format!(
                            "{} is not a shard output of `umbra maxdet search --out`: {e}",
                            f.display()
                        ))
                    }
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
