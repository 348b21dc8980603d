//! `excavator new <name> [--urdf FILE]`: the scaffold (`excavator-scaffold`), planned in
//! memory, then written: every target is checked first (no symbolic link anywhere below the
//! workspace root is followed), then each file is written through a temporary file and a
//! rename, the workspace manifest last.

use std::io::Write;
use std::path::Path;

use crate::Failure;
use crate::output::{replace_file, target};

pub fn new_machine(name: &str, urdf: Option<&Path>) -> Result<(), Failure> {
    let cwd = std::env::current_dir().map_err(|e| Failure::Usage(format!("cannot read the current directory: {e}")))?;
    let plan = excavator_scaffold::plan(&cwd, name, urdf).map_err(failure)?;
    let root = plan.root();
    let targets = plan
        .files()
        .map(|(relative, text)| target::check_below(root, relative, relative).map(|path| (relative, path, text)))
        .collect::<Result<Vec<_>, _>>()?;
    let mut written: Vec<&str> = Vec::new();
    for (relative, path, text) in targets {
        replace_file(&path, relative, text.as_bytes()).map_err(|f| match f {
            Failure::Run(m) | Failure::Usage(m) if !written.is_empty() => {
                Failure::Run(format!("{m} (already written: {})", written.join(", ")))
            }
            f => f,
        })?;
        written.push(relative);
    }
    let mut out = std::io::stdout().lock();
    out.write_all(plan.report().as_bytes()).and_then(|()| out.flush()).map_err(Failure::Output)?;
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
