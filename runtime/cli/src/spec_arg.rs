//! Commands that take a spec file: `check` and `urdf`.

use std::io::Write;
use std::path::Path;

use excavator_model::checks::{self, Margins};
use excavator_model::working_range::{self, Figure};
use excavator_spec::LoadedSpec;
use excavator_spec::ir::DatasheetFigure;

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

pub fn check(spec: Option<&Path>, format: CheckFormat, diagram: Option<&Path>) -> Result<(), Failure> {
    let (loaded, margins) = match load(spec) {
        // Scripts read the errors as JSON on stdout; people, as text on stderr (exit 1).
        Err(Failure::Invalid(d)) if format == CheckFormat::Json => {
            let errors: Vec<serde_json::Value> = d.iter().map(error_json).collect();
            let text = serde_json::to_string_pretty(&serde_json::json!({ "errors": errors }))
                .map_err(|e| Failure::Internal(format!("the errors do not serialise: {e}")))?;
            writeln!(std::io::stdout().lock(), "{text}").map_err(Failure::Output)?;
            return Err(Failure::Invalid(d));
        }
        other => other?,
    };
    let model = excavator_model::ReferenceModel::new(&loaded.spec);
    let figures = working_range::figures(&model);
    if let Some(path) = diagram {
        write_diagram(path, &model, &loaded.spec.name)?;
    }
    let mut out = std::io::stdout().lock();
    if format == CheckFormat::Json {
        let text = serde_json::to_string_pretty(&margins_json(&loaded, &margins, &figures))
            .map_err(|e| Failure::Internal(format!("the margins do not serialise: {e}")))?;
        return writeln!(out, "{text}").map_err(Failure::Output);
    }
    write!(out, "{}", excavator_spec::summary::summary(&loaded.spec)).map_err(Failure::Output)?;
    write!(out, "{}", checks::summary(&margins)).map_err(Failure::Output)?;
    write!(out, "{}", figures_text(&figures)).map_err(Failure::Output)?;
    writeln!(out, "ok: {} is a valid machine spec", loaded.source.display).map_err(Failure::Output)?;
    Ok(())
}

/// `{"spec": …, "stability": {"cylinders": {NAME: {"valve_gain_limit": …, …}}}}`: a valve-gain
/// limit beyond the search (`VALVE_GAIN_SEARCH_MAX`) is `null`.
fn margins_json(loaded: &LoadedSpec, margins: &Margins, figures: &Figures) -> serde_json::Value {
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
    // By the datasheet keys, which a figure the linkage cannot reach (no vertical arm inside
    // the limits) gives as `null`.
    let section = |forces: bool| {
        let values = figures.iter().filter(|(key, _)| key.is_force() == forces);
        serde_json::Value::Object(
            values.map(|(key, f)| (key.key().to_owned(), serde_json::json!(f.map(|f| f.value)))).collect(),
        )
    };
    serde_json::json!({
        "spec": loaded.source.display,
        "errors": [],
        "stability": { "cylinders": cylinders },
        "working_range": section(false),
        "digging_forces": section(true),
    })
}

type Figures = [(DatasheetFigure, Option<Figure>)];

/// One diagnostic as `check --format json` reports it.
fn error_json(d: &excavator_spec::Diagnostic) -> serde_json::Value {
    serde_json::json!({
        "file": d.file,
        "line": d.location.line,
        "column": d.location.column,
        "path": d.path,
        "message": d.message,
    })
}

/// The working-range diagram's size, pixels.
const DIAGRAM_SIZE: (u32, u32) = (1100, 900);

/// Draws the diagram into `path`: PNG for a name ending in `.png`, SVG otherwise.
fn write_diagram(path: &Path, model: &excavator_model::ReferenceModel, name: &str) -> Result<(), Failure> {
    use excavator_sim::report::{diagram, plots};
    let figure = diagram::diagram_of(model, name);
    let drawn = plots::render_sized(&figure, DIAGRAM_SIZE).map_err(Failure::Run)?;
    let png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let wanted = if png { ".png" } else { ".svg" };
    let Some((_, bytes)) = drawn.into_iter().find(|(file, _)| file.ends_with(wanted)) else {
        return Err(Failure::Internal(format!("the diagram was not drawn as {wanted}")));
    };
    std::fs::write(path, bytes)
        .map_err(|e| Failure::Usage(format!("{}: cannot write the diagram: {e}", path.display())))
}

/// The datasheet figures, as `check` prints them: each named by its key, at its pose (a
/// force at the joints it depends on: its own and those outboard of it).
fn figures_text(figures: &Figures) -> String {
    let joints = ["boom", "arm", "bucket"];
    let mut s = String::from(
        "working range (ISO 7135's terms, the bucket tip; docs/conventions.md, \"working range and digging forces\")\n",
    );
    let mut forces_begun = false;
    for (key, f) in figures {
        if key.is_force() && !forces_begun {
            s += "digging forces (ISO 6015's terms, at the relief pressure, at the tip)\n";
            forces_begun = true;
        }
        let name = key.key().replace('_', " ");
        let Some(f) = f else {
            s += &format!("  {name:<24}      n/a (not reachable inside the joint limits)\n");
            continue;
        };
        let from = match key {
            DatasheetFigure::BucketDiggingForce => 2,
            DatasheetFigure::ArmDiggingForce => 1,
            _ => 0,
        };
        let at: Vec<String> =
            (from..3).map(|j| format!("{} {}", joints[j], working_range::degrees(f.pose[j]))).collect();
        let (value, unit) =
            if key.is_force() { (format!("{:>8.2}", f.value / 1e3), "kN") } else { (format!("{:>8.3}", f.value), "m") };
        s += &format!("  {name:<24} {value} {unit} at ({} deg)\n", at.join(", "));
    }
    s
}

pub fn urdf(spec: &Path) -> Result<(), Failure> {
    let (loaded, margins) = load(Some(spec))?;
    let text = excavator_model::urdf_export::urdf(&loaded.spec, &margins.moment_arm);
    std::io::stdout().lock().write_all(text.as_bytes()).map_err(Failure::Output)
}
