//! `excavator machines`: the machines whose generated code this tool is built with.

use std::io::Write;

use crate::Failure;

/// One built-in machine: a generated crate and the spec it was generated from.
pub struct BuiltIn {
    pub name: &'static str,
    pub description: &'static str,
    /// The spec's path in the repository.
    pub spec_path: &'static str,
    /// The spec's text, compiled into this tool so that it runs anywhere.
    pub spec_text: &'static str,
    /// The other files the spec reads (its URDF), as (path in the repository, text), compiled
    /// in as well.
    pub files: &'static [(&'static str, &'static str)],
}

impl BuiltIn {
    /// The compiled-in spec, read and validated (structure, not yet the kinematic checks)
    /// without touching the disk: its URDF, if any, comes from [`BuiltIn::files`].
    pub fn load(&self) -> Result<excavator_spec::LoadedSpec, excavator_spec::Diagnostics> {
        use excavator_spec::SourceFile;
        let files: Vec<SourceFile> = self.files.iter().map(|(p, t)| SourceFile::in_memory(*p, *p, *t)).collect();
        excavator_spec::load_source_with(SourceFile::in_memory(self.spec_path, self.spec_path, self.spec_text), &files)
    }
}

/// Every built-in machine. Adding one: an entry here and an arm in [`with_machine!`].
pub const BUILT_IN: &[BuiltIn] = &[
    BuiltIn {
        name: pc05::Pc05::NAME,
        description: pc05::Pc05::DESCRIPTION,
        spec_path: "machine-specs/pc05.yaml",
        spec_text: include_str!("../../../machine-specs/pc05.yaml"),
        files: &[],
    },
    BuiltIn {
        name: mini::Mini::NAME,
        description: mini::Mini::DESCRIPTION,
        spec_path: "machine-specs/mini.yaml",
        spec_text: include_str!("../../../machine-specs/mini.yaml"),
        files: &[("machine-specs/mini.urdf", include_str!("../../../machine-specs/mini.urdf"))],
    },
    BuiltIn {
        name: large::Large::NAME,
        description: large::Large::DESCRIPTION,
        spec_path: "machine-specs/large.yaml",
        spec_text: include_str!("../../../machine-specs/large.yaml"),
        files: &[],
    },
];

/// Evaluates `$body` with `$m` bound to a reference to the generated machine called `$name`
/// (a `&str`); an unknown name is a usage error. The body must evaluate to
/// `Result<_, Failure>`.
macro_rules! with_machine {
    ($name:expr, |$m:ident| $body:expr) => {
        match $name {
            "pc05" => {
                let $m = &pc05::Pc05;
                $body
            }
            "mini" => {
                let $m = &mini::Mini;
                $body
            }
            "large" => {
                let $m = &large::Large;
                $body
            }
            other => Err($crate::machines::unknown(other)),
        }
    };
}
pub(crate) use with_machine;

/// The built-in machine called `name`.
pub fn find(name: &str) -> Result<&'static BuiltIn, Failure> {
    BUILT_IN.iter().find(|b| b.name == name).ok_or_else(|| unknown(name))
}

/// The error for a name that is not a built-in machine.
pub fn unknown(name: &str) -> Failure {
    let names: Vec<&str> = BUILT_IN.iter().map(|b| b.name).collect();
    Failure::Usage(format!("no built-in machine is called {name:?} (the built-in machines are {})", names.join(", ")))
}

pub fn list() -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    for b in BUILT_IN {
        writeln!(out, "{}\t{}\t{}", b.name, b.spec_path, b.description).map_err(Failure::Output)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_machine_has_a_dispatch_arm() {
        for b in BUILT_IN {
            let r: Result<usize, Failure> = with_machine!(b.name, |m| Ok(std::mem::size_of_val(m)));
            assert!(r.is_ok(), "{} has no arm in with_machine!", b.name);
        }
    }

    #[test]
    fn every_built_in_spec_loads_from_memory_and_passes_the_checks() {
        // The tests run in runtime/cli, where the repository's relative paths (such as
        // machine-specs/mini.urdf) do not resolve: whatever loads came from memory.
        for b in BUILT_IN {
            for (path, _) in b.files {
                assert!(!std::path::Path::new(path).exists(), "{path} resolves from {:?}", std::env::current_dir());
            }
            let loaded = b.load().unwrap_or_else(|d| panic!("{}: {d}", b.name));
            assert_eq!(loaded.spec.name, b.name);
            excavator_model::checks::validate(&loaded).unwrap_or_else(|d| panic!("{}: {d}", b.name));
        }
    }
}
