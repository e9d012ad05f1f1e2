//! Running the `bppt` binary from the command-line tests (native only).

use std::path::PathBuf;
use std::process::{Command, Output};

/// `bppt ARGS` run in the crate's folder (so `maps/...` resolves).
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bppt"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// The JSON `bppt ARGS` prints, after asserting that it succeeded (its stderr otherwise).
pub fn run_json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// (exit code, stdout, stderr) of `bppt ARGS` (-1 for a signal).
pub fn run_text(args: &[&str]) -> (i32, String, String) {
    let out = run(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh scratch folder for one test (`bppt-TEST-NAME-PID` under the system's temp).
pub fn temp_dir(test: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bppt-{test}-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
