//! Helpers shared by the integration tests.

use std::process::{Command, Output};

/// A command that runs the `fender` binary under test.
pub fn fender() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fender"))
}

/// Runs `command` and returns its output, failing the test with its stderr when it fails.
pub fn run_ok(command: &mut Command) -> Output {
    let out = command.output().expect("the command starts");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The repository root.
pub fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shared NHTSA 10146 folder (`FENDER_NHTSA_10146`, else `../shared/data/nhtsa-10146`), or
/// `None` with a skip message when it is absent. Under `CI` its absence fails the test: CI always
/// has `../shared` beside the clone.
pub fn nhtsa_dir() -> Option<std::path::PathBuf> {
    let dir = std::env::var_os("FENDER_NHTSA_10146")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| repo().join("../shared/data/nhtsa-10146"));
    if dir.join("v10146.EV5").exists() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "CI: the NHTSA 10146 data is missing at {} (../shared must sit beside the clone)",
        dir.display()
    );
    println!(
        "skipping: ../shared not found (NHTSA 10146 data; set FENDER_NHTSA_10146 to its folder)"
    );
    None
}

/// The keys of the JSON `energy` object that both models must give (docs/model.md, docs/3d.md).
pub const ENERGY_LEDGER_KEYS: [&str; 8] = [
    "initial_kinetic_j",
    "final_kinetic_j",
    "final_kinetic_bullet_j",
    "final_kinetic_target_j",
    "absorbed_by_law_j",
    "returned_by_law_j",
    "tyre_j",
    "contact_friction_j",
];
