//! No input makes the parser or the validator panic: arbitrary text, and the PC05 spec and
//! its URDF with random damage. Every rejection carries at least one diagnostic with a
//! position in the file.

use excavator_spec::{Diagnostics, SourceFile, load_source};
use excavator_tests::workspace_root;
use proptest::prelude::*;

fn pc05() -> String {
    std::fs::read_to_string(workspace_root().join("machine-specs/pc05.yaml")).unwrap_or_default()
}

fn assert_well_formed(result: Result<excavator_spec::LoadedSpec, Diagnostics>, file: &str) {
    if let Err(d) = result {
        assert!(!d.is_empty(), "a rejection without a diagnostic");
        for x in d.iter() {
            assert!(x.location.line >= 1 && x.location.column >= 1, "{x}");
            assert!(x.file == file || x.file.ends_with(".urdf"), "{x}");
        }
    }
}

fn check(text: String) {
    let source = SourceFile::in_memory("fuzz.yaml", "fuzz.yaml", text);
    assert_well_formed(load_source(source), "fuzz.yaml");
}

/// A damaged copy of `base`: a few byte-level or line-level edits.
fn damage(base: &str, edits: &[(u8, usize, String)]) -> String {
    let mut lines: Vec<String> = base.lines().map(str::to_owned).collect();
    for (kind, at, text) in edits {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let i = at % lines.len();
        match kind % 6 {
            0 => {
                lines.remove(i);
            }
            1 => lines.insert(i, text.clone()),
            2 => lines[i] = text.clone(),
            3 => {
                let l = &lines[i];
                let cut = l.char_indices().map(|(k, _)| k).nth(at % (l.chars().count() + 1)).unwrap_or(l.len());
                lines[i] = format!("{}{}{}", &l[..cut], text, &l[cut..]);
            }
            4 => {
                let j = (at / 7) % lines.len();
                lines.swap(i, j);
            }
            _ => {
                // Replace a value after a colon.
                if let Some((k, _)) = lines[i].split_once(": ") {
                    lines[i] = format!("{k}: {text}");
                }
            }
        }
    }
    lines.join("\n")
}

fn snippet() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("-1".to_owned()),
        Just("0".to_owned()),
        Just("1e308 m".to_owned()),
        Just(".nan".to_owned()),
        Just("[1, 2, 3]".to_owned()),
        Just("{ a: 1 }".to_owned()),
        Just("*alias".to_owned()),
        Just("&x [1]".to_owned()),
        Just("\"70 mm\"".to_owned()),
        Just("- ".to_owned()),
        Just("  ".to_owned()),
        Just("!!binary aGVsbG8=".to_owned()),
        "[a-z_]{1,12}: [0-9a-zA-Z .\\-\\[\\],{}:]{0,20}",
        "\\PC{0,16}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        check(text);
    }

    #[test]
    fn a_damaged_pc05_spec_never_panics(edits in prop::collection::vec((any::<u8>(), any::<usize>(), snippet()), 1..6)) {
        check(damage(&pc05(), &edits));
    }
}

proptest! {
    // Each case writes two files, so fewer cases; the YAML fuzzing above reaches the same
    // validator through far more paths.
    #![proptest_config(ProptestConfig { cases: 1_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn a_damaged_urdf_never_panics(edits in prop::collection::vec((any::<u8>(), any::<usize>(), snippet()), 1..5)) {
        let root = workspace_root();
        let urdf = std::fs::read_to_string(root.join("tests/corpus/urdf/pc05.urdf")).unwrap_or_default();
        let sidecar = std::fs::read_to_string(root.join("tests/corpus/urdf/pc05_urdf.yaml")).unwrap_or_default();
        let dir = std::env::temp_dir().join(format!("excavator-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| TestCaseError::fail(e.to_string()))?;
        std::fs::write(dir.join("pc05.urdf"), damage(&urdf, &edits)).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let source = SourceFile::in_memory("fuzz.yaml", dir.join("fuzz.yaml"), sidecar);
        assert_well_formed(load_source(source), "fuzz.yaml");
    }
}
