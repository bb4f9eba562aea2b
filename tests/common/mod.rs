//! Running the built `umbra` binary from integration tests.
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// Run umbra in `dir`: (exit code, stdout, stderr).
pub fn run_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run umbra");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Run umbra in the current directory: (exit code, stdout, stderr).
pub fn umbra(args: &[&str]) -> (i32, String, String) {
    run_in(Path::new("."), args)
}
