//! `excavator`: the command-line front end of the excavator controller compiler.
//!
//! Exit codes: 0 success; 1 the input is invalid (a spec with errors); 2 a usage error
//! (bad arguments, or a path that is not a readable file).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use excavator_spec::{Diagnostics, LoadedSpec, SourceFile};

/// The built-in default machine, the paper's Komatsu PC05-7.
const PC05_SPEC: &str = include_str!("../../../machine-specs/pc05.yaml");
const PC05_PATH: &str = "machine-specs/pc05.yaml";

#[derive(Parser, Debug)]
#[command(name = "excavator", version, about = "Controller compiler for hydraulic excavators")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a machine spec and print its summary (exit 0), or every error in it (exit 1).
    Check {
        /// The spec (YAML); without it, the built-in PC05 spec.
        spec: Option<PathBuf>,
    },
}

enum Failure {
    /// The input is wrong: exit 1.
    Invalid(Diagnostics),
    /// The command line is wrong, or names something that is not a readable file: exit 2.
    Usage(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        // The main job until the simulator exists: check the built-in machine.
        None => check(None),
        Some(Command::Check { spec }) => check(spec.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Invalid(d)) => {
            eprint!("{d}");
            eprintln!("error: {} problem{} found", d.len(), if d.len() == 1 { "" } else { "s" });
            ExitCode::from(1)
        }
        Err(Failure::Usage(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
    }
}

fn load(spec: Option<&Path>) -> Result<LoadedSpec, Failure> {
    match spec {
        None => excavator_spec::load_source(SourceFile::in_memory(PC05_PATH, PC05_PATH, PC05_SPEC))
            .map_err(Failure::Invalid),
        Some(path) => {
            let display = path.to_string_lossy().into_owned();
            match std::fs::metadata(path) {
                Err(e) => {
                    return Err(Failure::Usage(format!("{display}: cannot read the spec: {e}")));
                }
                Ok(m) if m.is_dir() => {
                    return Err(Failure::Usage(format!("{display}: is a directory, not a spec file")));
                }
                Ok(_) => {}
            }
            excavator_spec::load(path, &display).map_err(Failure::Invalid)
        }
    }
}

fn check(spec: Option<&Path>) -> Result<(), Failure> {
    let loaded = load(spec)?;
    print!("{}", excavator_spec::summary::summary(&loaded.spec));
    println!("ok: {} is a valid machine spec", loaded.source.display);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_well_formed() {
        Cli::command().debug_assert();
    }
}
