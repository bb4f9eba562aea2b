//! The `umbra` command line: parsing, calling the library, formatting.

mod cli;

fn main() {
    std::process::exit(cli::run());
}
