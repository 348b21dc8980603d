//! Commands that take a spec file: `check` and `urdf`.

use std::io::Write;
use std::path::Path;

use excavator_model::checks::{self, Margins};
use excavator_spec::LoadedSpec;

use crate::Failure;

/// Reads and fully checks a spec (structure and kinematics); `None` is the built-in PC05.
pub fn load(spec: Option<&Path>) -> Result<(LoadedSpec, Margins), Failure> {
    let loaded = match spec {
        None => return load_built_in(crate::machines::find("pc05")?),
        Some(path) => {
            let display = path.to_string_lossy().into_owned();
            match std::fs::metadata(path) {
                Err(e) => return Err(Failure::Usage(format!("{display}: cannot read the spec: {e}"))),
                Ok(m) if m.is_dir() => {
                    return Err(Failure::Usage(format!("{display}: is a directory, not a spec file")));
                }
                Ok(m) if !m.is_file() => {
                    return Err(Failure::Usage(format!(
                        "{display}: is not a regular file (a device, a pipe or a socket), not a spec file"
                    )));
                }
                Ok(_) => {}
            }
            excavator_spec::load(path, &display)
        }
    }
    .map_err(Failure::Invalid)?;
    print_warnings(&loaded);
    let margins = checks::validate(&loaded).map_err(Failure::Invalid)?;
    Ok((loaded, margins))
}

/// What the spec's files say that the model ignores, on stderr: never silent.
pub fn print_warnings(loaded: &LoadedSpec) {
    let mut err = std::io::stderr().lock();
    for w in loaded.warnings.iter() {
        let _ = writeln!(err, "warning: {w}");
    }
}

/// Reads and checks a built-in machine's compiled-in spec.
pub fn load_built_in(b: &crate::machines::BuiltIn) -> Result<(LoadedSpec, Margins), Failure> {
    let loaded = b.load().map_err(Failure::Invalid)?;
    let margins = checks::validate(&loaded).map_err(Failure::Invalid)?;
    Ok((loaded, margins))
}

/// How `check` reports a valid spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CheckFormat {
    /// The summary and margins, for people.
    Text,
    /// The cylinder loops' margins as one JSON object, for scripts.
    Json,
}

pub fn check(spec: Option<&Path>, format: CheckFormat) -> Result<(), Failure> {
    let (loaded, margins) = load(spec)?;
    let mut out = std::io::stdout().lock();
    if format == CheckFormat::Json {
        let text = serde_json::to_string_pretty(&margins_json(&loaded, &margins))
            .map_err(|e| Failure::Internal(format!("the margins do not serialise: {e}")))?;
        return writeln!(out, "{text}").map_err(Failure::Output);
    }
    write!(out, "{}", excavator_spec::summary::summary(&loaded.spec)).map_err(Failure::Output)?;
    write!(out, "{}", checks::summary(&margins)).map_err(Failure::Output)?;
    writeln!(out, "ok: {} is a valid machine spec", loaded.source.display).map_err(Failure::Output)?;
    Ok(())
}

/// `{"spec": …, "stability": {"cylinders": {NAME: {"valve_gain_limit": …, …}}}}`: a valve-gain
/// limit beyond the search (`VALVE_GAIN_SEARCH_MAX`) is `null`.
fn margins_json(loaded: &LoadedSpec, margins: &Margins) -> serde_json::Value {
    use excavator_spec::ir::Joint;
    let mut cylinders = serde_json::Map::new();
    for j in Joint::ALL {
        let c = &margins.stability.cylinders[j.index()];
        let corner = &c.worst_corner;
        cylinders.insert(
            j.key().to_owned(),
            serde_json::json!({
                "valve_gain_limit": c.valve_gain_limit,
                "worst_pole_radius": c.worst_pole_radius,
                "worst_corner": {
                    "valve_gain": corner.valve_gain,
                    "bulk_modulus": corner.bulk_modulus,
                    "moving_mass": corner.moving_mass,
                },
                "worst_point": { "stroke_m": c.worst_point.stroke, "reflected_mass_kg": c.worst_point.mass },
                "oil_column_rad_per_s": [c.oil_column.0, c.oil_column.1],
            }),
        );
    }
    serde_json::json!({
        "spec": loaded.source.display,
        "stability": { "cylinders": cylinders },
    })
}

pub fn urdf(spec: &Path) -> Result<(), Failure> {
    let (loaded, margins) = load(Some(spec))?;
    let text = excavator_model::urdf_export::urdf(&loaded.spec, &margins.moment_arm);
    std::io::stdout().lock().write_all(text.as_bytes()).map_err(Failure::Output)
}
