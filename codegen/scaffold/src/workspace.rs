//! The workspace a machine joins: finding its root, reading and editing its manifest
//! (toml_edit, so that its layout and comments survive), and the rules for a new machine's name.

use std::path::{Path, PathBuf};

use crate::Failure;

/// A text file of the workspace, read as specs are: a regular file of at most 4 MiB (a
/// Cargo.toml that is a FIFO or a link to /dev/zero must neither hang nor exhaust memory).
pub(crate) fn read_text(path: &Path, display: &str) -> Result<String, Failure> {
    excavator_spec::source::read_source(path, display)
        .map(|s| s.text)
        .map_err(|d| Failure::Usage(format!("cannot read {display}: {}", d.message)))
}

/// The nearest directory at or above `from` with a Cargo.toml that has a `[workspace]` and
/// a `machine-specs/` directory: the repository.
pub(crate) fn workspace_root(from: &Path) -> Result<PathBuf, Failure> {
    for dir in from.ancestors() {
        let manifest = dir.join("Cargo.toml");
        if dir.join("machine-specs").is_dir()
            && read_text(&manifest, "Cargo.toml").is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
        {
            return Ok(dir.to_path_buf());
        }
    }
    Err(Failure::Usage(format!(
        "no excavator workspace here: no directory from {} upwards has a Cargo.toml with [workspace] and a machine-specs/ directory (run `excavator new` in your clone of the repository)",
        from.display()
    )))
}

/// The workspace manifest, parsed; its layout and comments are kept when it is edited.
pub(crate) fn parse_manifest(manifest: &str) -> Result<toml_edit::DocumentMut, Failure> {
    manifest.parse().map_err(|e| Failure::Usage(format!("Cargo.toml is not valid TOML: {e}")))
}

/// The entries of `[workspace] members`.
pub(crate) fn members(manifest: &toml_edit::DocumentMut) -> Option<Vec<String>> {
    let array = manifest.get("workspace")?.get("members")?.as_array()?;
    Some(array.iter().filter_map(|v| v.as_str().map(str::to_owned)).collect())
}

/// The keys of `[workspace.dependencies]`.
pub(crate) fn workspace_dependencies(manifest: &toml_edit::DocumentMut) -> Vec<String> {
    let table = manifest.get("workspace").and_then(|w| w.get("dependencies")).and_then(|d| d.as_table_like());
    table.map(|t| t.iter().map(|(k, _)| k.to_owned()).collect()).unwrap_or_default()
}

/// The `name` of a package manifest's `[package]`.
pub(crate) fn package_name(manifest: &str) -> Option<String> {
    let doc: toml_edit::DocumentMut = manifest.parse().ok()?;
    doc.get("package")?.get("name")?.as_str().map(str::to_owned)
}

/// Why `name` cannot be a new machine of this workspace, if so.
pub(crate) fn check_name(name: &str, root: &Path, manifest: &toml_edit::DocumentMut) -> Result<(), Failure> {
    let bad = |why: String| {
        Failure::Usage(format!(
            "bad machine name {name:?}: {why} (the name is the spec's file name, the crate's name and, in UpperCamelCase, the generated type's)"
        ))
    };
    // The spec's rule (`excavator check` and `machine!` apply the same one); what follows is
    // this workspace's: the crate must not exist yet.
    if let Some(why) = excavator_spec::names::machine_name_problem(name) {
        return Err(bad(why));
    }
    let taken = |other: &str| other == name || other.replace('-', "_") == name;
    if let Some(dep) = workspace_dependencies(manifest).iter().find(|d| taken(d)) {
        return Err(bad(format!(
            "the workspace already has a crate called {dep} (Cargo.toml [workspace.dependencies])"
        )));
    }
    let members = members(manifest)
        .ok_or_else(|| Failure::Usage("Cargo.toml has no `members = [...]` array in [workspace]".into()))?;
    for m in &members {
        if let Some(package) =
            read_text(&root.join(m).join("Cargo.toml"), "Cargo.toml").ok().and_then(|t| package_name(&t))
            && taken(&package)
            && m != &format!("generated/{name}")
        {
            return Err(bad(format!("the workspace member {m} is already the package {package}")));
        }
    }
    let existing: Vec<String> =
        [format!("machine-specs/{name}.yaml"), format!("machine-specs/{name}.urdf"), format!("generated/{name}")]
            .into_iter()
            .filter(|p| root.join(p).exists())
            .chain(
                members
                    .iter()
                    .filter(|m| **m == format!("generated/{name}"))
                    .map(|m| format!("{m} in Cargo.toml's members")),
            )
            .collect();
    if !existing.is_empty() {
        return Err(Failure::Usage(format!(
            "a machine called {name:?} already exists ({}): pick another name, or remove it first",
            existing.join(", ")
        )));
    }
    Ok(())
}

/// `manifest` with `member` added to `[workspace] members`, after its last `generated/`
/// entry (else at the end), in the style of the entry before it.
pub(crate) fn add_member(manifest: &toml_edit::DocumentMut, member: &str) -> Result<String, String> {
    let mut doc = manifest.clone();
    let array = doc
        .get_mut("workspace")
        .and_then(|w| w.get_mut("members"))
        .and_then(|m| m.as_array_mut())
        .ok_or("no `members = [...]` array in [workspace]")?;
    let entries: Vec<Option<&str>> = array.iter().map(toml_edit::Value::as_str).collect();
    let after = entries.iter().rposition(|e| e.is_some_and(|e| e.starts_with("generated/")));
    let at = after.map_or(array.len(), |i| i + 1);
    let style = after.or_else(|| array.len().checked_sub(1)).and_then(|i| array.get(i)).map(|v| v.decor().clone());
    array.insert(at, member);
    if let (Some(style), Some(value)) = (style, array.get_mut(at)) {
        *value.decor_mut() = style;
    }
    Ok(doc.to_string())
}
