//! The checked-in zoo is what the generator writes: its specs, its test files and its
//! README. `UPDATE_SNAPSHOTS=1` (or `cargo run -p excavator-zoo --bin write-zoo`) rewrites
//! them.

use std::path::Path;

#[test]
fn the_checked_in_zoo_is_current() {
    let zoo = excavator_zoo::zoo().unwrap_or_else(|e| panic!("{e}"));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut stale = Vec::new();
    for (path, text) in &zoo.files {
        let file = dir.join(path);
        if excavator_tests::updating_snapshots() {
            std::fs::write(&file, text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            continue;
        }
        match std::fs::read_to_string(&file) {
            Ok(old) if old == *text => {}
            Ok(old) => {
                let line = old
                    .lines()
                    .zip(text.lines())
                    .position(|(a, b)| a != b)
                    .unwrap_or(old.lines().count().min(text.lines().count()));
                stale.push(format!(
                    "{path} is stale from line {}:\n  checked in: {}\n  generated:  {}",
                    line + 1,
                    old.lines().nth(line).unwrap_or("(end of file)"),
                    text.lines().nth(line).unwrap_or("(end of file)")
                ));
            }
            Err(e) => stale.push(format!("{path}: {e}")),
        }
    }
    let written: Vec<&str> = zoo.files.iter().map(|(p, _)| p.as_str()).collect();
    for entry in std::fs::read_dir(dir.join("specs")).unwrap_or_else(|e| panic!("specs/: {e}")).flatten() {
        let relative = format!("specs/{}", entry.file_name().to_string_lossy());
        if !written.contains(&relative.as_str()) {
            stale.push(format!("{relative} is not written by the generator any more: remove it"));
        }
    }
    assert!(
        stale.is_empty(),
        "the zoo is stale (rerun `cargo run -p excavator-zoo --bin write-zoo`, or UPDATE_SNAPSHOTS=1, after checking the change):\n{}",
        stale.join("\n")
    );
}
