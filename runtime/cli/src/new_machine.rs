//! `excavator new <name> [--urdf FILE]`: the scaffold (`excavator-scaffold`), planned in
//! memory, written, and reported.

use std::path::Path;

use crate::Failure;

pub fn new_machine(name: &str, urdf: Option<&Path>) -> Result<(), Failure> {
    let cwd = std::env::current_dir().map_err(|e| Failure::Usage(format!("cannot read the current directory: {e}")))?;
    let plan = excavator_scaffold::plan(&cwd, name, urdf).map_err(failure)?;
    let report = plan.write().map_err(failure)?;
    print!("{report}");
    for w in &plan.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

fn failure(f: excavator_scaffold::Failure) -> Failure {
    match f {
        excavator_scaffold::Failure::Usage(m) => Failure::Usage(m),
        excavator_scaffold::Failure::Internal(m) => Failure::Internal(m),
    }
}
