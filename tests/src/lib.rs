//! Helpers shared by the cross-crate integration tests in `tests/tests/`.

pub mod allocations;
pub mod callgrind;
pub mod generated;
pub mod self_tests;

use std::path::{Path, PathBuf};

/// The workspace root (the parent of this package).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// Whether snapshots should be rewritten instead of compared (`UPDATE_SNAPSHOTS=1`).
pub fn updating_snapshots() -> bool {
    std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1")
}

/// Compares `actual` with the committed snapshot at `path`, or rewrites it when updating.
/// Returns a description of the mismatch.
pub fn check_snapshot(path: &Path, actual: &str) -> Result<(), String> {
    if updating_snapshots() {
        std::fs::write(path, actual).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        return Ok(());
    }
    let expected = std::fs::read_to_string(path).map_err(|e| {
        format!("{}: cannot read the snapshot ({e}); run with UPDATE_SNAPSHOTS=1 to create it", path.display())
    })?;
    if expected == actual {
        Ok(())
    } else {
        Err(format!(
            "{} is stale (rerun with UPDATE_SNAPSHOTS=1 after checking the change)\n--- expected\n{expected}--- actual\n{actual}",
            path.display()
        ))
    }
}

/// Applies text edits to `base`; each `find` must occur exactly once, so that an edit
/// which no longer matches its base fails loudly instead of silently doing nothing.
pub fn apply_edits(base: &str, edits: &[(&str, &str)]) -> Result<String, String> {
    let mut text = base.to_owned();
    for (find, replace) in edits {
        match text.matches(find).count() {
            1 => text = text.replacen(find, replace, 1),
            n => return Err(format!("the edit {find:?} matches {n} times (expected once)")),
        }
    }
    Ok(text)
}

/// The PC05 spec with its linkage read from `tests/corpus/urdf/pc05.urdf` instead of
/// written out: the base of the URDF cases of the corpus. Derived from `pc05.yaml`, so the
/// two cannot drift apart.
pub fn pc05_urdf_sidecar(pc05: &str) -> Result<String, String> {
    let start = pc05.find("\nlinkage:\n").ok_or("pc05.yaml has no linkage section")?;
    let end = pc05.find("\ncylinders:\n").ok_or("pc05.yaml has no cylinders section")?;
    let machine = pc05.find("machine:\n").ok_or("pc05.yaml has no machine section")?;
    let text = format!(
        "# machine-specs/pc05.yaml with its linkage read from a URDF instead of written out: the\n\
         # base of the URDF cases of the invalid-spec corpus, and the check that both routes give\n\
         # the same machine. Generated from pc05.yaml by tests/tests/corpus.rs (UPDATE_SNAPSHOTS=1).\n\n\
         {}\nlinkage:\n  urdf: pc05.urdf                       # the linkage of machine-specs/pc05.yaml, as a URDF\n  \
         joints: {{ boom: boom_joint, arm: arm_joint, bucket: bucket_joint }}\n  tip_frame: bucket_tip\n{}",
        &pc05[machine..start],
        &pc05[end..]
    );
    let renamed = [
        ("link: base,", "link: base_link,"),
        ("link: boom,", "link: boom_link,"),
        ("link: arm,", "link: arm_link,"),
        ("link: bucket,", "link: bucket_link,"),
    ]
    .iter()
    .fold(text, |t, (a, b)| t.replace(a, b));
    Ok(renamed.replacen("  name: pc05\n", "  name: pc05_urdf\n", 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_must_match_exactly_once() {
        assert_eq!(apply_edits("a b c", &[("b", "x")]), Ok("a x c".to_owned()));
        assert!(apply_edits("a b b", &[("b", "x")]).is_err());
        assert!(apply_edits("a c", &[("b", "x")]).is_err());
    }
}
