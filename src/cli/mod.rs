//! Command-line interface. Each subcommand lives in its own file; all of them
//! return an exit code (0 success, 1 a failed check or regression, 2 bad input).

mod design;
mod det;
mod families;
pub(crate) mod info;
mod mask;
mod maxdet;
pub(crate) mod progress;
mod simulate;
mod verify;

use clap::{Parser, Subcommand};

/// umbra: checks, evaluates and simulates the theory of occluder-based imaging.
#[derive(Parser)]
#[command(name = "umbra", version, about)]
struct Cli {
    /// Show progress on standard error even when standard output is not a terminal.
    #[arg(long, global = true)]
    progress: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the claims catalog (theorems/) and write docs/verdicts.md.
    Verify(verify::Args),
    /// Exact checks of a 0/1 mask.
    Mask {
        #[command(subcommand)]
        command: mask::MaskCommand,
    },
    /// List the admissible lengths of every difference-set family.
    Families(families::Args),
    /// Build one family's sequence and print or save it.
    Construct(families::ConstructArgs),
    /// Rank candidate apertures (flat menus, pinhole, random, edge, open, lens) by MI and MSE.
    Design(design::Args),
    /// Exact determinant of a circulant.
    Det(det::Args),
    /// Exact finite-n MI and LMMSE error of a mask (FFT).
    Mi(info::MiArgs),
    /// Closed-form n -> infinity MI of an aperture.
    Limit(info::LimitArgs),
    /// Measure error against run time for every approximating method; write docs/accuracy.md.
    Accuracy {
        /// Output directory.
        #[arg(long, default_value = "docs")]
        dir: std::path::PathBuf,
    },
    /// Figs 3-12 and 3-13 (random on-off MI against p, correlated scene): SVGs and a table.
    Figures {
        /// Output directory.
        #[arg(long, default_value = "docs")]
        dir: std::path::PathBuf,
    },
    /// Simulate a scene file: effect-driven operator, noisy observation, LMMSE reconstruction.
    Simulate(simulate::Args),
    /// Optimal transmissivity p* of random on-off masks.
    Pstar(info::PstarArgs),
    /// Maximal determinants of binary circulants: exhaustive search, merge.
    Maxdet {
        #[command(subcommand)]
        command: maxdet::MaxdetCommand,
    },
}

/// Print an error for the user and return exit code 2.
pub fn fail(msg: impl std::fmt::Display) -> i32 {
    eprintln!("error: {msg}");
    2
}

/// Write `text` to standard output. A closed pipe (`| head`) ends the process quietly with
/// status 0; any other write error (a full device) ends it with a message and status 2. Output
/// files are written atomically and checkpoints saved before any printing, so ending here loses
/// nothing.
pub fn out(text: &str) -> i32 {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    match o.write_all(text.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => 0,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(2)
        }
    }
}

/// `println!` through [`out`]: never panics on a closed pipe or a full device.
macro_rules! outln {
    () => {{
        $crate::cli::out("\n");
    }};
    ($($t:tt)*) => {{
        $crate::cli::out(&format!("{}\n", format_args!($($t)*)));
    }};
}
pub(crate) use outln;

/// Write each (name, bytes) into `dir` atomically, saying so on standard error; 2 at the first
/// file that cannot be written.
pub fn write_files(dir: &std::path::Path, files: Vec<(String, Vec<u8>)>) -> i32 {
    for (name, bytes) in files {
        let path = dir.join(&name);
        if let Err(e) = umbra::io::atomic_write(&path, &bytes) {
            return fail(format!("cannot write {}: {e}", path.display()));
        }
        eprintln!("wrote {}", path.display());
    }
    0
}

/// Print a value as pretty JSON (through [`out`]).
pub fn print_json<T: serde::Serialize>(v: &T) -> i32 {
    match serde_json::to_string_pretty(v) {
        Ok(s) => out(&format!("{s}\n")),
        Err(e) => fail(format!("cannot serialise the output: {e}")),
    }
}

/// Parse the arguments and run the subcommand.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print to stdout: a write that fails (a full device) is an
            // error, exit 2, like every other output of umbra.
            if e.use_stderr() {
                let _ = e.print();
                return 2;
            }
            use std::io::Write;
            let text = e.render().to_string();
            let mut out = std::io::stdout().lock();
            return match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                Ok(()) => 0,
                Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => 0,
                Err(err) => {
                    eprintln!("error: cannot write the help text to standard output: {err}");
                    2
                }
            };
        }
    };
    progress::set_asked(cli.progress);
    match cli.command {
        Command::Verify(a) => verify::run(a),
        Command::Mask { command } => mask::run(command),
        Command::Families(a) => families::run(a),
        Command::Construct(a) => families::construct(a),
        Command::Det(a) => det::run(a),
        Command::Design(a) => design::run(a),
        Command::Maxdet { command } => maxdet::run(command),
        Command::Mi(a) => info::mi(a),
        Command::Limit(a) => info::limit(a),
        Command::Pstar(a) => info::pstar(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Accuracy { dir } => info::accuracy(&dir),
        Command::Figures { dir } => info::figures(&dir),
    }
}
