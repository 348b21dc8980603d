//! The machine-spec language of the excavator controller compiler.
//!
//! A spec is YAML (optionally with the linkage in a URDF). [`load`] reads it, deserializes
//! its structure with serde_yaml, and validates it into a [`MachineSpec`] with every number
//! in SI. Every problem is reported, not just the first, as a [`Diagnostic`] that names the
//! file, line and column, the YAML path and the rule:
//!
//! ```text
//! machine-specs/x.yaml:42:12: cylinders.arm.stroke: expected a length, got "210 bar" (a pressure)
//! ```
//!
//! This crate has no proc-macro dependencies: the CLI, the reference model, the code
//! emitter and the proc-macro all build on it.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod diagnostics;
pub mod edit;
pub mod geometry;
pub mod names;
pub mod plausible;
pub mod raw;
pub mod source;
pub mod summary;
pub mod units;
pub mod urdf;
pub mod urdf_numbers;
pub mod validate;
pub mod yaml_index;

/// The IR and its arithmetic live in `excavator-ir`, which links no parser; they are part of
/// this crate's interface as they always were.
pub use excavator_ir::{can, fmt, ir};

use std::path::{Path, PathBuf};

pub use diagnostics::{Diagnostic, Diagnostics, Location};
pub use ir::MachineSpec;
pub use source::SourceFile;
use validate::context::Context;
use yaml_index::SourceIndex;

/// A spec that passed validation, with what is needed to report later findings (the
/// reference model's kinematic checks) against the same file.
#[derive(Clone, Debug)]
pub struct LoadedSpec {
    pub spec: MachineSpec,
    pub source: SourceFile,
    pub index: SourceIndex,
    /// Every file read: the YAML and, when there is one, the URDF.
    pub files: Vec<PathBuf>,
    /// What the files say that the model does not use (URDF elements it ignores), each
    /// with its position: for the tools to print.
    pub warnings: Diagnostics,
}

impl LoadedSpec {
    /// A diagnostic at the YAML node `path` of this spec.
    pub fn diagnostic(&self, path: &str, message: impl Into<String>) -> Diagnostic {
        self.source.error(self.index.locate(path), path, message)
    }
}

/// Reads and validates the spec at `path`; `display` is the name diagnostics use for it
/// (usually the path as the user typed it).
pub fn load(path: &Path, display: &str) -> Result<LoadedSpec, Diagnostics> {
    let source = source::read_source(path, display)?;
    load_source(source)
}

/// Validates a spec that is already in memory. Relative URDF paths resolve against the
/// directory of `source.path`.
pub fn load_source(source: SourceFile) -> Result<LoadedSpec, Diagnostics> {
    load_source_with(source, &[])
}

/// As [`load_source`], with the files the spec refers to (its URDF) also in memory: a file
/// whose `path` is the one a reference resolves to (`a/b/../c` and `a/c` are the same) is
/// used instead of reading the disk, so that a spec compiled into a program (with
/// `include_str!`) loads anywhere.
pub fn load_source_with(source: SourceFile, companions: &[SourceFile]) -> Result<LoadedSpec, Diagnostics> {
    if source.text.trim().is_empty() {
        return Err(source.error(Location::START, "", "the file is empty (expected a machine spec)").into());
    }
    let raw: raw::RawSpec = serde_yaml::from_str(&source.text).map_err(|e| yaml_error(&source, &e))?;
    // serde_yaml accepted the text, so the event parser sees the same document; if it
    // disagrees on some corner of YAML, diagnostics fall back to 1:1 rather than fail.
    let index = SourceIndex::build(&source.text).unwrap_or_default();
    let mut files = vec![source.path.clone()];
    let mut cx = Context::new(&source, &index);
    cx.companions = companions;
    let spec = validate::validate(&mut cx, &raw, &mut files);
    let (mut diagnostics, mut warnings) = (cx.diagnostics, cx.warnings);
    diagnostics.sort();
    warnings.sort();
    match spec {
        Some(spec) if diagnostics.is_empty() => Ok(LoadedSpec { spec, source, index, files, warnings }),
        _ => {
            if diagnostics.is_empty() {
                // Every `None` above comes with a diagnostic; this guards the invariant.
                diagnostics.push(source.error(
                    Location::START,
                    "",
                    "the spec is invalid (internal: no reason recorded)",
                ));
            }
            Err(diagnostics)
        }
    }
}

/// A serde_yaml error (syntax, unknown field, wrong structure) as a diagnostic: its own
/// location, its message without the trailing "at line L column C".
fn yaml_error(source: &SourceFile, e: &serde_yaml::Error) -> Diagnostics {
    let location = e.location().map_or(Location::START, |l| Location { line: l.line(), column: l.column() });
    let mut message = strip_position(&e.to_string());
    if message.starts_with("repetition limit exceeded") || message.starts_with("recursion limit exceeded") {
        message = format!(
            "the YAML nests or repeats aliases beyond serde_yaml's limits ({message}); a machine spec needs neither"
        );
    }
    // serde_yaml prefixes the YAML path ("cylinders.boom: unknown field ..."); keep it as
    // the diagnostic's path.
    let (path, message) = match message.split_once(": ") {
        Some((p, m)) if !p.contains(' ') && !p.is_empty() => (p.to_owned(), m.to_owned()),
        _ => (String::new(), message),
    };
    source.error(location, path, message).into()
}

/// Removes serde_yaml's " at line L column C" from a message (it may stand mid-sentence),
/// since the diagnostic already starts with the position.
fn strip_position(message: &str) -> String {
    let mut out = message.to_owned();
    while let Some(start) = out.find(" at line ") {
        let rest = &out[start + " at line ".len()..];
        let digits = |s: &str| s.bytes().take_while(u8::is_ascii_digit).count();
        let n = digits(rest);
        let Some(after) = rest[n..].strip_prefix(" column ") else { break };
        let m = digits(after);
        if n == 0 || m == 0 {
            break;
        }
        let end = start + " at line ".len() + n + " column ".len() + m;
        out.replace_range(start..end, "");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{SourceFile, load_source, load_source_with, strip_position};

    const MINI: &str = include_str!("../../../machine-specs/mini.yaml");
    const MINI_URDF: &str = include_str!("../../../machine-specs/mini.urdf");
    /// A directory that does not exist, so that nothing can come from the disk.
    const NOWHERE: &str = "/nonexistent-excavator-dir/machine-specs";

    fn mini() -> SourceFile {
        SourceFile::in_memory("machine-specs/mini.yaml", format!("{NOWHERE}/mini.yaml"), MINI)
    }

    #[test]
    fn a_urdf_in_memory_is_used_instead_of_the_disk() {
        let urdf = SourceFile::in_memory("mini.urdf", format!("{NOWHERE}/mini.urdf"), MINI_URDF);
        let loaded = load_source_with(mini(), &[urdf]).unwrap_or_else(|d| panic!("{d}"));
        assert_eq!(loaded.spec.linkage.joint_names[0], "boom_joint");
        assert_eq!(loaded.files.len(), 2);
        // The same reference, written with a detour, is the same file.
        let detour = SourceFile::in_memory("mini.urdf", format!("{NOWHERE}/../machine-specs/./mini.urdf"), MINI_URDF);
        assert!(load_source_with(mini(), &[detour]).is_ok());
    }

    #[test]
    fn without_the_urdf_in_memory_the_disk_is_read_and_the_error_names_the_file() {
        let d = load_source(mini()).err().unwrap_or_else(|| panic!("loaded a URDF from nowhere"));
        let text = d.to_string();
        assert!(text.contains("linkage.urdf: cannot use the URDF machine-specs/mini.urdf"), "{text}");
        // Another file in memory does not stand in for it.
        let other = SourceFile::in_memory("other.urdf", format!("{NOWHERE}/other.urdf"), MINI_URDF);
        assert!(load_source_with(mini(), &[other]).is_err());
    }

    #[test]
    fn errors_in_a_urdf_in_memory_are_reported_against_its_name() {
        let broken = SourceFile::in_memory("x", format!("{NOWHERE}/mini.urdf"), "<robot name=\"mini\">\n  <link");
        let d = load_source_with(mini(), &[broken]).err().unwrap_or_else(|| panic!("loaded broken XML"));
        let text = d.to_string();
        assert!(text.starts_with("machine-specs/mini.urdf:"), "{text}");
        assert!(text.contains("not well-formed XML"), "{text}");
    }

    /// Class 1 (readers) of issue 18: a URDF nested far deeper than any URDF is refused at
    /// the element where it goes too deep, before urdf-rs (which recurses) sees it; the
    /// 2 MiB stack of a test thread overflowed at some tens of thousands of levels.
    #[test]
    fn readers_a_deeply_nested_urdf_is_refused_with_its_position() {
        for levels in [crate::urdf::MAX_XML_DEPTH, 200_000] {
            let deep = format!("{}{}", "<a>".repeat(levels), "</a>".repeat(levels));
            let text = MINI_URDF.replacen("</robot>", &format!("\n{deep}</robot>"), 1);
            // The line the first <a> is on.
            let line = text[..text.find("<a>").unwrap_or(0)].lines().count() + 1;
            let urdf = SourceFile::in_memory("mini.urdf", format!("{NOWHERE}/mini.urdf"), text);
            let result = load_source_with(mini(), &[urdf]);
            if levels == crate::urdf::MAX_XML_DEPTH {
                // The root and these levels: one too many.
                let text = result.err().map(|d| d.to_string()).unwrap_or_default();
                assert!(text.contains("elements nested 65 deep here"), "{text}");
            } else {
                let text = result.err().map(|d| d.to_string()).unwrap_or_default();
                // Under the root, the 64th <a> is the 65th level.
                let column = 3 * 63 + 1;
                assert!(text.starts_with(&format!("machine-specs/mini.urdf:{line}:{column}: ")), "{text}");
                assert!(text.contains("at most 64"), "{text}");
            }
        }
        // 63 levels under the root are a URDF (its extra elements are only ignored).
        let deep = format!("{}{}", "<a>".repeat(63), "</a>".repeat(63));
        let text = MINI_URDF.replacen("</robot>", &format!("{deep}</robot>"), 1);
        let urdf = SourceFile::in_memory("mini.urdf", format!("{NOWHERE}/mini.urdf"), text);
        assert!(load_source_with(mini(), &[urdf]).is_ok());
    }

    #[test]
    fn positions_are_stripped_wherever_they_stand() {
        assert_eq!(strip_position("bad at line 4 column 8, while parsing"), "bad, while parsing");
        assert_eq!(strip_position("unknown field `x` at line 3 column 1"), "unknown field `x`");
        assert_eq!(strip_position("at line is fine"), "at line is fine");
    }
}
