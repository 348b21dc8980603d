//! Hostile specs made from the PC05's: the shipped spec with a few edits, and `check` on
//! one, with its message located on the edited line (so that a change to the PC05 spec
//! elsewhere does not move the expectations).

use crate::harness::{Case, workspace_root};

/// A file of the workspace.
pub fn read(path: &str) -> String {
    std::fs::read_to_string(workspace_root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `base` with each `(from, to)` replaced; each `from` must occur exactly once.
pub fn edit(base: &str, edits: &[(&str, &str)]) -> String {
    let mut text = base.to_owned();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The 1-based line of `text` on which `needle` starts.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.find(needle).map_or(0, |i| text[..i].lines().count() + usize::from(text[..i].ends_with('\n') || i == 0))
}

/// `args` on `spec.yaml`, the PC05 with `edits`: refused (exit 1) with `message`, in which
/// `{line}` is the line of the first edit; the spec is left as it was.
pub fn refused(name: &str, args: &[&str], edits: &[(&str, &str)], message: &str) -> Case {
    let base = read("machine-specs/pc05.yaml");
    let message = message.replace("{line}", &line_of(&base, edits[0].0).to_string());
    Case::new(name, args)
        .file("spec.yaml", edit(&base, edits))
        .exit(1)
        .stderr_has(&message)
        .stderr_lacks("panicked")
        .unchanged("spec.yaml")
}

/// `excavator check spec.yaml` on the PC05 with `edits`: [`refused`].
pub fn check(name: &str, edits: &[(&str, &str)], message: &str) -> Case {
    refused(name, &["check", "spec.yaml"], edits, message)
}
