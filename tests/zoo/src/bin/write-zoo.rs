//! `cargo run -p excavator-zoo --bin write-zoo`: writes the machine zoo (`tests/zoo/specs/`,
//! `tests/zoo/tests/zoo_*.rs`, `tests/zoo/README.md`), checks every written spec as the
//! macro will (`excavator_model::checks::load_and_check`) and prints the coverage;
//! `--margins` also prints each spec's kinematic margins as `excavator check` does.

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let margins = match std::env::args().nth(1).as_deref() {
        None => false,
        Some("--margins") => true,
        Some(other) => return Err(format!("unknown argument {other:?} (usage: write-zoo [--margins])")),
    };
    let zoo = excavator_zoo::zoo()?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let specs = dir.join("specs");
    std::fs::create_dir_all(&specs).map_err(|e| format!("{}: {e}", specs.display()))?;
    // Files of seeds that are no longer written.
    let keep: Vec<&str> = zoo.files.iter().map(|(p, _)| p.as_str()).collect();
    for entry in std::fs::read_dir(&specs).map_err(|e| format!("{}: {e}", specs.display()))?.flatten() {
        let relative = format!("specs/{}", entry.file_name().to_string_lossy());
        if !keep.contains(&relative.as_str()) {
            std::fs::remove_file(entry.path()).map_err(|e| format!("{relative}: {e}"))?;
            println!("removed {relative}");
        }
    }
    let mut written = 0;
    for (path, text) in &zoo.files {
        let file = dir.join(path);
        if std::fs::read_to_string(&file).ok().as_deref() != Some(text.as_str()) {
            std::fs::write(&file, text).map_err(|e| format!("{}: {e}", file.display()))?;
            written += 1;
        }
    }
    for s in &zoo.seeds {
        let relative = format!("specs/{}.yaml", s.name());
        let (_, m) = excavator_model::checks::load_and_check(&dir.join(&relative), &format!("tests/zoo/{relative}"))
            .map_err(|d| format!("the written spec does not pass the check:\n{d}"))?;
        if margins {
            println!("{relative}:\n{}", excavator_model::checks::summary(&m));
        }
    }
    println!("{}", zoo.checklist);
    println!("{}", zoo.table);
    println!(
        "{} seeds, {} files ({written} changed); every written spec passes excavator check",
        zoo.seeds.len(),
        zoo.files.len()
    );
    Ok(())
}
