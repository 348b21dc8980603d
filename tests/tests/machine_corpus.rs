//! The machine corpus: every spec in `machine-specs/` is a machine the project ships, so
//! each must pass `excavator check`, have its crate in `generated/<name>/` (the pattern
//! `excavator new` writes) as a member of the workspace — so that `cargo test --workspace`
//! builds it and runs its generated tests against the reference model — with a current
//! `expanded.rs`, and close the digging loop in a short simulation. A new machine is covered
//! by adding its spec and crate; nothing here names one.
//!
//! `UPDATE_SNAPSHOTS=1` rewrites stale expansions.

mod dig;

use std::path::Path;

use excavator_tests::{check_snapshot, workspace_root};

/// The `members` array of the workspace's Cargo.toml.
fn workspace_members(root: &Path) -> Vec<String> {
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap_or_else(|e| panic!("Cargo.toml: {e}"));
    let start = manifest.find("members = [").unwrap_or_else(|| panic!("Cargo.toml has no members array"));
    let rest = &manifest[start + "members = [".len()..];
    let end = rest.find(']').unwrap_or_else(|| panic!("Cargo.toml's members array is not closed"));
    rest[..end]
        .lines()
        .map(|l| l.split('#').next().unwrap_or_default())
        .flat_map(|l| l.split(','))
        .map(|s| s.trim().trim_matches('"').to_owned())
        .filter(|s| !s.is_empty())
        .collect()
}

/// What is wrong with the machine of the spec at `path` (empty: nothing).
fn problems(root: &Path, members: &[String], path: &Path) -> Vec<String> {
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let display = format!("machine-specs/{file}");
    let (loaded, _) = match excavator_model::checks::load_and_check(path, &display) {
        Ok(ok) => ok,
        Err(d) => return vec![format!("{display} does not pass `excavator check`:\n{d}")],
    };
    let name = loaded.spec.name.clone();
    let mut out = Vec::new();
    if file != format!("{name}.yaml") {
        out.push(format!("{display}: the machine is called {name:?}, so its spec should be machine-specs/{name}.yaml"));
    }
    let dir = root.join("generated").join(&name);
    let member = format!("generated/{name}");
    if !members.contains(&member) {
        out.push(format!("{member} is not a member of the workspace (Cargo.toml `members`)"));
    }
    if !dir.is_dir() {
        out.push(format!(
            "{member}/ does not exist: a machine's crate is generated/<name>/ as `excavator new` writes it (see generated/mini)"
        ));
        return out;
    }
    let read = |p: &str| std::fs::read_to_string(dir.join(p)).map_err(|e| format!("{member}/{p}: {e}"));
    match read("Cargo.toml") {
        Ok(t) if t.contains(&format!("name = \"{name}\"")) => {}
        Ok(_) => out.push(format!("{member}/Cargo.toml does not name the package {name:?}")),
        Err(e) => out.push(e),
    }
    let spec_literal = format!("../../machine-specs/{file}");
    match read("src/lib.rs") {
        Ok(t) if t.contains(&format!("excavator::machine!({spec_literal:?});")) => {}
        Ok(_) => out.push(format!("{member}/src/lib.rs does not expand {spec_literal}")),
        Err(e) => out.push(e),
    }
    if let Err(e) = read("tests/expansion.rs") {
        out.push(e);
    }
    match excavator_emit::emit(&loaded, &spec_literal).map(|code| excavator_emit::pretty(&code, &spec_literal)) {
        Ok(Ok(text)) => {
            if let Err(e) = check_snapshot(&dir.join("expanded.rs"), &text) {
                out.push(e.lines().next().unwrap_or_default().to_owned());
            }
        }
        Ok(Err(e)) => out.push(format!("{display}: the expansion does not format: {e}")),
        Err(d) => out.push(format!("{display}: the compiler rejects it:\n{d}")),
    }
    // The first 4 s of the dig: the approach in free space and the bucket's entry into the
    // soil (the full dig is tests/tests/closed_loop.rs), with that test's bounds.
    match dig::dig(path, Some(4.0)) {
        Ok(d) => {
            let closed = d.finite
                && d.contact_at.is_some()
                && d.free_rms <= dig::FREE_RMS_BOUND * d.reach
                && d.free_max <= dig::FREE_MAX_BOUND * d.reach
                && d.impedance_rms <= dig::IMPEDANCE_RMS_BOUND * d.reach
                && d.impedance_max <= dig::IMPEDANCE_MAX_BOUND * d.reach
                && d.valve_rms.iter().all(|v| *v <= dig::VALVE_RMS_BOUND);
            if !closed {
                out.push(format!("the short dig does not close the loop: {d}"));
            }
        }
        Err(e) => out.push(format!("the short dig does not run: {e}")),
    }
    out
}

#[test]
fn every_machine_spec_is_a_checked_compiled_simulated_workspace_crate() {
    let root = workspace_root();
    let members = workspace_members(&root);
    let specs = dig::specs();
    let mut failures = Vec::new();
    for path in &specs {
        failures.extend(problems(&root, &members, path));
    }
    // And every crate in generated/ has its spec.
    let names: Vec<String> =
        specs.iter().filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned())).collect();
    for entry in std::fs::read_dir(root.join("generated")).unwrap_or_else(|e| panic!("generated/: {e}")).flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.path().is_dir() && !names.contains(&name) {
            failures.push(format!("generated/{name} has no spec machine-specs/{name}.yaml"));
        }
    }
    assert!(failures.is_empty(), "{} problem(s):\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn the_members_parser_reads_the_workspace() {
    let members = workspace_members(&workspace_root());
    assert!(members.iter().any(|m| m == "generated/pc05"), "{members:?}");
    assert!(members.iter().any(|m| m == "tests"), "{members:?}");
}
