//! `excavator`: the command-line front end of the excavator controller compiler.
//!
//! Exit codes: 0 success; 1 the input is invalid (a spec with errors, malformed input
//! lines); 2 a usage error (bad arguments, or a path that is not a readable file).

mod can_commands;
mod eval;
mod expand;
mod identify;
mod machines;
mod new_machine;
mod output;
mod signals;
mod simulate;
mod spec_arg;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use excavator_spec::Diagnostics;

#[derive(Parser, Debug)]
#[command(name = "excavator", version, about = "Controller compiler for hydraulic excavators")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a machine spec and print its summary and margins (exit 0), or every error
    /// in it (exit 1).
    Check {
        /// The spec (YAML); without it, the built-in PC05 spec.
        spec: Option<PathBuf>,
        /// `text` (the summary, the margins and the datasheet figures) or `json` (the
        /// cylinder loops' margins, {"stability": {"cylinders": {NAME: {"valve_gain_limit",
        /// "worst_pole_radius", …}}}}, and the datasheet figures in SI, {"working_range":
        /// {"max_digging_reach", …}, "digging_forces": {"bucket_digging_force", …}}; for an
        /// invalid spec, {"errors": [{"file", "line", "column", "path", "message"}]} and exit 1).
        #[arg(long, value_enum, default_value = "text")]
        format: spec_arg::CheckFormat,
        /// Also draw the working-range diagram, as datasheets draw it: the side view with
        /// the ground, the envelope of the bucket tip, the machine at three poses and the
        /// ISO 7135 figures; SVG, or PNG when FILE ends in .png.
        #[arg(long, value_name = "FILE")]
        diagram: Option<PathBuf>,
    },
    /// Evaluate the model on JSON lines from stdin: each line {"q": [θ2, θ3, θ4], "qd":
    /// [...], "qdd": [...], "id": ...} (qdd optional, zero if absent; id optional, any JSON
    /// value) gives one line of "line" (the input's line number), "id" (echoed, if given),
    /// D, C, C_qd, G, tau, tip, J, Jdot_qd, y and A (the moment arms, the diagonal of Ã).
    /// A malformed line (or one over 64 KiB) and a state at which the model is not finite
    /// are reported on stderr with their line number and give no output; exit 1 at the end.
    #[command(group = clap::ArgGroup::new("model").required(true).args(["spec", "machine"]))]
    Eval {
        /// The spec, evaluated by the reference model.
        #[arg(long)]
        spec: Option<PathBuf>,
        /// A built-in machine (see `excavator machines`), evaluated by its generated code.
        #[arg(long)]
        machine: Option<String>,
    },
    /// Print the code `excavator::machine!` generates for a spec, formatted. The path is
    /// also what the generated tests load the spec from, relative to the manifest directory
    /// of the crate that compiles the code (as the macro's argument is).
    Expand {
        /// The spec (YAML).
        spec: PathBuf,
    },
    /// List the built-in machines (the generated crates this tool is built with).
    Machines,
    /// Add a machine to the workspace: machine-specs/<name>.yaml (its linkage from the URDF
    /// when one is given, everything else placeholders that pass `excavator check`),
    /// generated/<name>/, and its entry in Cargo.toml's members. Run in the repository.
    New {
        /// The machine's name: a lower-case Rust identifier (it names the spec, the crate and
        /// the generated type).
        name: String,
        /// A URDF with the linkage: the boom, arm and bucket are its first chain of three
        /// revolute joints about ±y, the tip a link fixed to the bucket link.
        #[arg(long, value_name = "FILE")]
        urdf: Option<PathBuf>,
    },
    /// Write the spec's linkage as a URDF (for RViz, Pinocchio, MuJoCo) to stdout.
    Urdf {
        /// The spec (YAML).
        spec: PathBuf,
    },
    #[command(flatten)]
    Sim(simulate::SimCommand),
    /// Fit the links' mass properties and the cylinders' friction to a logged run (a
    /// `simulate` CSV, best of `--task excite`): weighted least squares on the dynamics'
    /// regressor, each estimate with its standard error, the condition number and the
    /// torque prediction error on a held-out part of the log. A log that does not excite
    /// the parameters is refused, naming them.
    Identify(identify::IdentifyArgs),
    #[command(flatten)]
    Can(can_commands::CanCommand),
}

/// Why a command failed.
pub enum Failure {
    /// The input is wrong: exit 1.
    Invalid(Diagnostics),
    /// Some input lines were wrong (already reported): exit 1.
    BadLines(usize),
    /// The command line is wrong, or names something that is not a readable file: exit 2.
    Usage(String),
    /// Writing standard output failed (a closed pipe, a full disk): exit 1.
    Output(std::io::Error),
    /// A simulation could not run (a task that does not fit the machine, a plant that
    /// diverged) or its figures could not be drawn: exit 1.
    Run(String),
    /// A bug of this tool, reported rather than a panic: exit 1.
    Internal(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        // The main job: PC05 digging sandy loam under impedance control, into out/.
        None => simulate::default_job(),
        Some(Command::Check { spec, format, diagram }) => spec_arg::check(spec.as_deref(), format, diagram.as_deref()),
        Some(Command::Eval { spec: Some(spec), .. }) => eval::eval_spec(&spec),
        Some(Command::Eval { machine, .. }) => eval::eval_machine(machine.as_deref().unwrap_or_default()),
        Some(Command::Expand { spec }) => expand::expand(&spec),
        Some(Command::Machines) => machines::list(),
        Some(Command::New { name, urdf }) => new_machine::new_machine(&name, urdf.as_deref()),
        Some(Command::Urdf { spec }) => spec_arg::urdf(&spec),
        Some(Command::Sim(command)) => simulate::run(command),
        Some(Command::Identify(args)) => identify::identify(&args),
        Some(Command::Can(command)) => can_commands::run(command),
    };
    // What is still buffered for stdout goes now, so that a failure to write it is reported
    // rather than lost at exit.
    let result = result.and_then(|()| std::io::Write::flush(&mut std::io::stdout()).map_err(Failure::Output));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Invalid(d)) => {
            eprint!("{d}");
            eprintln!("error: {} problem{} found", d.len(), if d.len() == 1 { "" } else { "s" });
            ExitCode::from(1)
        }
        Err(Failure::BadLines(n)) => {
            eprintln!("error: {n} input line{} could not be evaluated", if n == 1 { "" } else { "s" });
            ExitCode::from(1)
        }
        Err(Failure::Usage(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Output(e)) => {
            eprintln!("error: cannot write the output: {}", output::reason(&e));
            ExitCode::from(1)
        }
        Err(Failure::Run(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
        Err(Failure::Internal(m)) => {
            eprintln!("internal error: {m}");
            ExitCode::from(1)
        }
    }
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
