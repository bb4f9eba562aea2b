//! The `umbra` command line: parsing, calling the library, formatting.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
