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

pub fn check(spec: Option<&Path>) -> Result<(), Failure> {
    let (loaded, margins) = load(spec)?;
    let mut out = std::io::stdout().lock();
    write!(out, "{}", excavator_spec::summary::summary(&loaded.spec)).map_err(Failure::Output)?;
    write!(out, "{}", checks::summary(&margins)).map_err(Failure::Output)?;
    writeln!(out, "ok: {} is a valid machine spec", loaded.source.display).map_err(Failure::Output)?;
    Ok(())
}

pub fn urdf(spec: &Path) -> Result<(), Failure> {
    let (loaded, margins) = load(Some(spec))?;
    let text = excavator_model::urdf_export::urdf(&loaded.spec, &margins.moment_arm);
    std::io::stdout().lock().write_all(text.as_bytes()).map_err(Failure::Output)
}
