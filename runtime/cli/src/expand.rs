//! `excavator expand`: the code the `machine!` macro generates for a spec, formatted.

use std::io::Write;
use std::path::Path;

use crate::Failure;

pub fn expand(spec: &Path) -> Result<(), Failure> {
    let (loaded, _) = crate::spec_arg::load(Some(spec))?;
    let written = spec.to_string_lossy();
    let code = excavator_emit::emit(&loaded, &written).map_err(Failure::Invalid)?;
    // The emitter's output always parses; if it ever does not, that is a bug to report
    // with the parser's words, not a panic.
    let text = excavator_emit::pretty(&code, &written)
        .map_err(|e| Failure::Internal(format!("the generated code does not parse: {e}")))?;
    std::io::stdout().lock().write_all(text.as_bytes()).map_err(Failure::Output)
}
