//! Command-line interface. Each subcommand lives in its own file and returns an [`Outcome`]: an
//! exit code (0 success, 1 a failed check or regression) or a [`CliError`] (exit code 2, bad
//! input or a file that cannot be written), printed once by [`run`].

mod blind;
mod corner;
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
use std::process::ExitCode;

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
    /// The corner camera (thesis 4.1, 4.2.1): simulate a floor video, reconstruct one, corner errors.
    Corner {
        #[command(subcommand)]
        command: corner::CornerCommand,
    },
    /// Blind occluder estimation (thesis 4.5): simulate a video, estimate the occluder, reconstruct the scene.
    Blind {
        #[command(subcommand)]
        command: blind::BlindCommand,
    },
}

/// The command-line value parser of a modelling choice: its words (and older spellings) are the
/// enum's own [`umbra::info::model::Word`] list, so `--help` and the library accept the same.
pub fn words<T>() -> impl clap::builder::TypedValueParser<Value = T>
where
    T: umbra::info::model::Word + Clone + Send + Sync,
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        T::ALL
            .iter()
            .map(|v| PossibleValue::new(v.word()).aliases(v.aliases().iter().copied())),
    )
    .try_map(|s: String| T::parse(&s))
}

/// What a command ends with: an exit code (0 success, 1 a failed check or regression) or an
/// error (exit code 2, printed once by [`run`]).
pub type Outcome = Result<ExitCode, CliError>;

/// Why a command refused or stopped: always exit code 2, printed as `error: ...`.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The library refused (bad input, with the key and the accepted values) or failed; its
    /// source is kept.
    #[error(transparent)]
    Api(#[from] umbra::api::ApiError),
    /// An argument the command line itself refuses: the flag, what is wrong and what is accepted.
    #[error("{flag}: {message}")]
    Arg {
        /// The flag or argument (`--row`, `--aperture`, ...).
        flag: &'static str,
        /// What is wrong with it and what would be accepted.
        message: String,
    },
    /// A result that could not be saved and was printed to standard output instead.
    #[error("{source} (the {what} is printed above)")]
    PrintedInstead {
        /// What was printed (`mask`, `result`).
        what: &'static str,
        /// Why it could not be saved.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A file that cannot be written (checked before long work, or at the end).
    #[error("{flag}{}cannot write {}: {source}", if flag.is_empty() { "" } else { ": " }, path.display())]
    Write {
        /// The flag that named the file, or empty for a default location.
        flag: &'static str,
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
}

impl CliError {
    /// A refused argument.
    pub fn arg(flag: &'static str, message: impl Into<String>) -> CliError {
        CliError::Arg {
            flag,
            message: message.into(),
        }
    }

    /// A file named by `flag` (or by default, when `flag` is empty) that cannot be written.
    pub fn write(flag: &'static str, path: &std::path::Path, source: std::io::Error) -> CliError {
        CliError::Write {
            flag,
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Library errors reach the command line through [`umbra::api::ApiError`], which keeps each as
/// its source.
macro_rules! through_api {
    ($($t:ty),* $(,)?) => {$(
        impl From<$t> for CliError {
            fn from(e: $t) -> CliError {
                CliError::Api(e.into())
            }
        }
    )*};
}
through_api!(
    umbra::info::InfoError,
    umbra::mask::MaskError,
    umbra::sim::scene::SceneError,
    umbra::claims::ClaimError,
    umbra::exact::det::DetError,
    umbra::families::FamilyError,
    umbra::maxdet::SearchError,
    umbra::plot::PlotError,
    serde_json::Error,
);

/// Check, before any long work, that a file `flag` names can be written.
pub fn check_writable(flag: &'static str, path: &std::path::Path) -> Result<(), CliError> {
    umbra::io::check_writable(path).map_err(|e| CliError::write(flag, path, e))
}

/// Write `bytes` to `path` atomically, saying so on standard error.
pub fn write_file(flag: &'static str, path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    umbra::io::atomic_write(path, bytes).map_err(|e| CliError::write(flag, path, e))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Write `text` to standard output. A closed pipe (`| head`) ends the process quietly with
/// status 0; any other write error (a full device) ends it with a message and status 2. Output
/// files are written atomically and checkpoints saved before any printing, so ending here loses
/// nothing.
pub fn out(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    match o.write_all(text.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => (),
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

/// Write each (name, bytes) into `dir` atomically, saying so on standard error; stops at the
/// first file that cannot be written.
pub fn write_files(dir: &std::path::Path, files: Vec<(String, Vec<u8>)>) -> Outcome {
    for (name, bytes) in files {
        write_file("--dir", &dir.join(&name), &bytes)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Check, before any long work, that the files a command writes into `dir` can be written.
pub fn check_dir(dir: &std::path::Path, files: &[&str]) -> Result<(), CliError> {
    files.iter().try_for_each(|f| check_writable("--dir", &dir.join(f)))
}

/// Print a value as pretty JSON (through [`out`]).
pub fn print_json<T: serde::Serialize>(v: &T) -> Outcome {
    let s = serde_json::to_string_pretty(v)?;
    out(&format!("{s}\n"));
    Ok(ExitCode::SUCCESS)
}

/// Parse the arguments and run the subcommand; an error is printed here, once.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print to stdout: a write that fails (a full device) is an
            // error, exit 2, like every other output of umbra.
            if e.use_stderr() {
                let _ = e.print();
                return ExitCode::from(2);
            }
            use std::io::Write;
            let text = e.render().to_string();
            let mut out = std::io::stdout().lock();
            return match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(err) => {
                    eprintln!("error: cannot write the help text to standard output: {err}");
                    ExitCode::from(2)
                }
            };
        }
    };
    progress::set_asked(cli.progress);
    let outcome = match cli.command {
        Command::Verify(a) => verify::run(a),
        Command::Mask { command } => mask::run(command),
        Command::Families(a) => families::run(a),
        Command::Construct(a) => families::construct(a),
        Command::Det(a) => det::run(a),
        Command::Design(a) => design::run(a),
        Command::Maxdet { command } => maxdet::run(command),
        Command::Corner { command } => corner::run(command),
        Command::Blind { command } => blind::run(command),
        Command::Mi(a) => info::mi(a),
        Command::Limit(a) => info::limit(a),
        Command::Pstar(a) => info::pstar(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Accuracy { dir } => info::accuracy(&dir),
        Command::Figures { dir } => info::figures(&dir),
    };
    outcome.unwrap_or_else(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })
}

/// Where a path really points: the end of its symlink chain, with its directory made absolute
/// and canonical (so `a.npy`, `./a.npy` and `$PWD/a.npy` agree before the file exists).
pub(crate) fn identity(p: &std::path::Path) -> std::path::PathBuf {
    let t = umbra::io::output_target(p).unwrap_or_else(|_| p.to_path_buf());
    let dir = match t.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    match (std::fs::canonicalize(&dir), t.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => t,
    }
}

/// Refuse two outputs on one path, and an output on an input (the second write would silently
/// replace the first, or destroy the input); then check each output can be written.
pub(crate) fn distinct(
    inputs: &[(&'static str, &std::path::Path)],
    outputs: &[(&'static str, Option<&std::path::Path>)],
) -> Result<(), CliError> {
    let given: Vec<(&'static str, &std::path::Path)> = outputs.iter().filter_map(|(f, p)| p.map(|p| (*f, p))).collect();
    for (i, (fa, a)) in given.iter().enumerate() {
        for (fb, b) in &given[i + 1..] {
            if identity(a) == identity(b) {
                return Err(CliError::arg(
                    fb,
                    format!("{} is also the {fa} file: give two different paths", b.display()),
                ));
            }
        }
        for (fi, inp) in inputs {
            if identity(a) == identity(inp) {
                return Err(CliError::arg(
                    fa,
                    format!("{} is the {fi} being read: write the output elsewhere", a.display()),
                ));
            }
        }
    }
    for (f, p) in &given {
        check_writable(f, p)?;
    }
    Ok(())
}
