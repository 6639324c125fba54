//! Helpers shared by the binary's end-to-end tests.
#![allow(dead_code)]

use std::process::Command;

/// The `o2a` binary under test.
pub fn o2a() -> Command {
    Command::new(env!("CARGO_BIN_EXE_o2a"))
}

/// Runs `cmd`, asserting success; its stdout and stderr together.
pub fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "command failed: {cmd:?}\n{text}");
    text
}

/// Marks the finished run in `dir` as interrupted (`run.json` back to
/// running), so the next `o2a run` resumes it.
pub fn mark_unfinished(dir: &std::path::Path) {
    let meta = std::fs::read_to_string(dir.join("run.json")).unwrap();
    std::fs::write(
        dir.join("run.json"),
        meta.replace("\"complete\"", "\"running\""),
    )
    .unwrap();
}
