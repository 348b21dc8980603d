//! `excavator identify LOG`: fits the spec's link mass properties and cylinder friction to
//! a logged run and prints them; `--out` writes the spec with them in place. The work is
//! `excavator_sim::identification`'s; this reads the files and writes the result.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use excavator_model::ReferenceModel;
use excavator_sim::identification::log::{JointLog, read_csv};
use excavator_sim::identification::{Settings, TorqueSource, identify_log, score};
use excavator_spec::MachineSpec;

use crate::Failure;
use crate::simulate::{MachineArg, spec_with_urdf};

#[derive(Args, Debug, Clone)]
pub struct IdentifyArgs {
    /// The log: a CSV written by `excavator simulate` (its `_meas` columns, what the
    /// sensors read) or a candump log of the machine's status frames (`excavator sil`,
    /// `run`, or the machine's own bus), best of `--task excite`.
    pub log: PathBuf,
    #[command(flatten)]
    pub machine: MachineArg,
    /// Where the joint torques come from: `pressures` (A₁P₁ − A₂P₂, which carry the
    /// cylinders' friction, identified too) or `pins` (the load pins, after friction).
    #[arg(long, default_value = "pressures", value_parser = ["pressures", "pins"])]
    pub torque: String,
    /// The zero-phase low-pass filter's cutoff, Hz.
    #[arg(long, default_value_t = Settings::default().cutoff)]
    pub cutoff: f64,
    /// The share of the log, at its end, left out of the fit to score the prediction.
    #[arg(long, default_value_t = Settings::default().held_out)]
    pub held_out: f64,
    /// The plant's own spec (a perturbed run's plant.yaml), to score the identification
    /// against: D and G over 100 poses, and the friction.
    #[arg(long)]
    pub truth: Option<PathBuf>,
    /// Write the spec with the identified values in place (comments and layout kept, each
    /// changed line marked); a URDF linkage gets `linkage.inertias` and a copy of its URDF
    /// beside the new file.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn identify(args: &IdentifyArgs) -> Result<(), Failure> {
    let display = args.log.to_string_lossy().into_owned();
    let text = std::fs::read(&args.log).map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    let text = String::from_utf8(text).map_err(|e| {
        Failure::Run(format!(
            "{display}: byte {} is not UTF-8: not a CSV written by `excavator simulate`",
            e.utf8_error().valid_up_to()
        ))
    })?;
    if !(args.cutoff.is_finite() && args.cutoff > 0.0) {
        return Err(Failure::Usage(format!("--cutoff: must be a positive frequency in Hz (got {})", args.cutoff)));
    }
    if !(0.0..0.9).contains(&args.held_out) {
        return Err(Failure::Usage(format!("--held-out: must be a share from 0 to 0.9 (got {})", args.held_out)));
    }
    let (loaded, urdf) = spec_with_urdf(&args.machine)?;
    let truth = match &args.truth {
        Some(path) => Some(crate::spec_arg::load(Some(path))?.0.spec),
        None => None,
    };
    let log = if is_candump(&text) {
        let name = match &args.machine.spec {
            Some(_) => None,
            None => Some(args.machine.machine.as_deref().unwrap_or("pc05")),
        };
        candump_log(&text, &display, name, &loaded.spec)?
    } else {
        read_csv(&text, &display).map_err(Failure::Run)?
    };
    let model = ReferenceModel::new(&loaded.spec);
    let settings = Settings {
        cutoff: args.cutoff,
        held_out: args.held_out,
        torque: if args.torque == "pins" { TorqueSource::LoadPins } else { TorqueSource::Pressures },
        ..Settings::default()
    };
    let report =
        identify_log(&model, &loaded.spec, &log, &settings).map_err(|e| Failure::Run(format!("{display}: {e}")))?;
    let mut out = std::io::stdout().lock();
    write!(out, "{}", report.describe(&display)).map_err(Failure::Output)?;
    if let (Some(truth), Some(path)) = (&truth, &args.truth) {
        let s = score(&loaded.spec, &report, truth);
        write!(out, "{}", s.describe(&path.to_string_lossy())).map_err(Failure::Output)?;
    }
    if let Some(path) = &args.out {
        let name = log_name(&args.log);
        let copy = urdf.as_ref().map(|_| urdf_beside(path));
        let mut text = report.write_into(&loaded, &name).map_err(|e| Failure::Run(format!("--out: {e}")))?;
        if let Some((urdf_path, urdf_name)) = &copy {
            text = excavator_spec::edit::apply(
                &text,
                &[excavator_spec::edit::Edit {
                    path: "linkage.urdf".into(),
                    change: excavator_spec::edit::Change::Text(urdf_name.clone()),
                    note: "a copy".into(),
                }],
                &[],
            )
            .map_err(|e| Failure::Run(format!("--out: {e}")))?;
            write_file(urdf_path, urdf.as_deref().unwrap_or_default())?;
        }
        write_file(path, &text)?;
        // What was written must be a spec `check` accepts.
        crate::spec_arg::load(Some(path))?;
        writeln!(out, "wrote {} (it passes `excavator check`)", path.display()).map_err(Failure::Output)?;
        if let Some((p, _)) = copy {
            writeln!(out, "wrote {}", p.display()).map_err(Failure::Output)?;
        }
    }
    Ok(())
}

/// A candump `-l` log's lines start with the frame's time in parentheses.
fn is_candump(text: &str) -> bool {
    text.lines().find(|l| !l.trim().is_empty()).is_some_and(|l| l.trim_start().starts_with('('))
}

/// The status frames of a candump log (from `sil`, `run` or a machine) as the signals
/// identification reads: each joint's angle, chamber pressures and ram force, on the grid of
/// their messages' cycle.
fn candump_log(text: &str, display: &str, machine: Option<&str>, spec: &MachineSpec) -> Result<JointLog, Failure> {
    use excavator_can::replay;
    use excavator_spec::ir::{Joint, SignalKind};
    let codec = crate::can_commands::codec_of(machine, &spec.can)?;
    let mut parsed = excavator_can::candump::read_log(text.as_bytes())
        .map_err(|e| Failure::Usage(format!("{display}: cannot read the log: {e}")))?;
    replay::prepare(&mut parsed, None).map_err(|e| Failure::Run(format!("{display}: {e}")))?;
    let layout = excavator_can::codec::Codec::layout(&codec);
    let mut rows = Vec::new();
    let decoded = replay::decode_log(parsed, &codec, layout, |t, v| rows.push((t, v.to_vec())));
    if let Some(first) = decoded.malformed.first().or(decoded.unused.first()) {
        eprintln!(
            "warning: {display}: {} lines not used ({} malformed, {} not decodable), the first at line {}: {}",
            decoded.malformed.len() + decoded.unused.len(),
            decoded.malformed.len(),
            decoded.unused.len(),
            first.line,
            first.message
        );
    }
    let kinds: Vec<SignalKind> = Joint::ALL
        .iter()
        .flat_map(|&j| {
            [
                SignalKind::JointAngle(j),
                SignalKind::HeadPressure(j),
                SignalKind::RodPressure(j),
                SignalKind::RamForce(j),
            ]
        })
        .collect();
    let s = replay::resample(&rows, &decoded.columns, layout, &kinds)
        .map_err(|e| Failure::Run(format!("{display}: {e}")))?;
    let per_joint = |signal: usize| -> Vec<[f64; 3]> {
        (0..s.time.len()).map(|k| [0, 1, 2].map(|j| s.values[4 * j + signal][k])).collect()
    };
    Ok(JointLog {
        time: s.time.clone(),
        joint_angles: per_joint(0),
        head_pressures: per_joint(1),
        rod_pressures: per_joint(2),
        ram_forces: per_joint(3),
    })
}

/// The log's file name, for the comments of the spec written from it.
fn log_name(log: &Path) -> String {
    log.file_name().map_or_else(|| log.to_string_lossy().into_owned(), |n| n.to_string_lossy().into_owned())
}

/// `fit.yaml` → (`fit.urdf` beside it, "fit.urdf").
fn urdf_beside(spec: &Path) -> (PathBuf, String) {
    let path = spec.with_extension("urdf");
    let name = path.file_name().map_or_else(|| "identified.urdf".into(), |n| n.to_string_lossy().into_owned());
    (path, name)
}

fn write_file(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::Run(format!("{}: cannot write: {e}", path.display())))
}
