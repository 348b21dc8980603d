//! The machine zoo: machine specs written from fixed seeds over the spec language's space of
//! conventions (joint axes ±y, YAML and URDF linkages, unusual names, both four-bar
//! assemblies, cylinders on either side of their joints, the base frame above, at and below
//! the ground, tips off the bucket's x axis, joint ranges across ±π/2, 0.5 t to 50 t), each
//! compiled by `excavator::machine!` in `tests/zoo/tests/zoo_*.rs` with the self-tests the
//! macro generates. They are test fixtures, not built-in machines: CI had no machine that
//! exercised most of these conventions in the generated code.
//!
//! `cargo run -p excavator-zoo --bin write-zoo` writes `specs/`, the test files and
//! `README.md` (with the coverage table); `tests/snapshot.rs` regenerates them in memory and
//! fails when the checked-in files are stale (`UPDATE_SNAPSHOTS=1` rewrites them).
//! [`design`] says how a seed becomes a machine.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod coverage;
pub mod design;
pub mod geometry;
pub mod render;
pub mod rng;

use std::fmt::Write as _;

pub use design::{Proto, Seed};

/// The number of seeds: one per row of the 16-row orthogonal array of [`design::Choices`].
pub const SEEDS: u64 = 16;
/// Seeds per test file (`tests/zoo_a.rs`, …): the files compile in parallel.
pub const SEEDS_PER_PART: u64 = 4;

/// The zoo: every seed, and the files that hold it (paths relative to `tests/zoo/`).
pub struct Zoo {
    pub seeds: Vec<Seed>,
    pub attributes: Vec<coverage::Attributes>,
    pub files: Vec<(String, String)>,
    pub table: String,
    pub checklist: String,
}

/// Makes every seed (in parallel), checks the coverage and renders the files.
pub fn zoo() -> Result<Zoo, String> {
    let proto = Proto::load()?;
    let results: Vec<Result<Seed, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..SEEDS)
            .map(|n| {
                scope.spawn({
                    let proto = &proto;
                    move || design::make(proto, n)
                })
            })
            .collect();
        handles
            .into_iter()
            .enumerate()
            .map(|(n, h)| {
                h.join().unwrap_or_else(|_| Err(format!("{}: the generator panicked", design::name(n as u64))))
            })
            .collect()
    });
    let mut seeds = Vec::new();
    let mut errors = Vec::new();
    for r in results {
        match r {
            Ok(s) => seeds.push(s),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(errors.join("\n"));
    }
    let attributes: Vec<coverage::Attributes> = seeds.iter().map(coverage::attributes).collect();
    let checklist = coverage::checklist(&attributes)?;
    let table = coverage::table(&attributes);
    let mut files = Vec::new();
    for s in &seeds {
        files.push((format!("specs/{}.yaml", s.name()), s.yaml.clone()));
        if let Some(u) = &s.urdf {
            files.push((format!("specs/{}.urdf", s.name()), u.clone()));
        }
    }
    for first in (0..SEEDS).step_by(SEEDS_PER_PART as usize) {
        let last = (first + SEEDS_PER_PART).min(SEEDS) - 1;
        files.push((format!("tests/{}.rs", render::part(first)), part_file(first, last)));
    }
    files.push(("README.md".to_owned(), readme(&table, &checklist)));
    Ok(Zoo { seeds, attributes, files, table, checklist })
}

/// The test file of seeds `first..=last`.
fn part_file(first: u64, last: u64) -> String {
    let part = render::part(first);
    let mut o = format!(
        "//! Seeds {first}–{last} of the machine zoo (tests/zoo/README.md), each compiled by `excavator::machine!`\n\
         //! in a module of its own, with the self-tests the macro generates. Written by\n\
         //! `cargo run -p excavator-zoo --bin write-zoo`: do not edit. One seed alone:\n\
         //! `cargo test -p excavator-zoo --test {part} {}::`.\n",
        design::name(first)
    );
    for n in first..=last {
        let name = design::name(n);
        let _ = write!(o, "\nmod {name} {{\n    excavator::machine!(\"specs/{name}.yaml\");\n}}\n");
    }
    o
}

fn readme(table: &str, checklist: &str) -> String {
    format!(
        "# The machine zoo

Test fixtures, not machines: {SEEDS} machine specs written from fixed seeds by
`cargo run -p excavator-zoo --bin write-zoo` (`src/`), each compiled by `excavator::machine!`
(`tests/zoo_*.rs`, {SEEDS_PER_PART} seeds a file so that the files build in parallel) and put
through the self-tests the macro generates (the generated code against the reference model to
1e-10, IK∘FK, the inverse cylinder maps, Jacobians against finite differences, D symmetric
positive definite, Ḋ − 2C skew, bad inputs, CAN round trips, the controllers). They cover the
conventions of the spec language that the built-in machines leave out.

```sh
cargo test -p excavator-zoo                            # every seed, and that the files are current
cargo test -p excavator-zoo seed_07::                  # one seed
cargo test -p excavator-zoo --test zoo_b seed_07::     # one seed, building only its file
cargo run -p excavator-zoo --bin write-zoo             # rewrite specs/, tests/zoo_*.rs and this file
```

`tests/snapshot.rs` regenerates everything in memory and fails when a checked-in file is stale
(`UPDATE_SNAPSHOTS=1` or the binary rewrites them).

## How a seed becomes a machine

`src/design.rs` has the details; every spec's header says what its seed exercises and how its
numbers were made.

- **What it exercises.** The binary choices (each joint's axis sign, YAML or URDF, the
  four-bar's assembly, each cylinder's side of its joint, a non-zero angle offset on each
  joint, the boom, arm and bucket frames turned, the two-pin cylinders' base pins on the
  child) are the rows of the 16 × 15 two-level orthogonal array of strength 2: each value
  appears in 8 seeds and every pair of values in 4, and the three axis signs are three
  independent bits of the seed, so all 8 combinations appear twice. The base frame is at,
  above and below the ground in turn; the classes are 16 steps from 0.5 t to 50 t.
- **The machine.** The PC05 of `machine-specs/pc05.yaml`, every length, mass, pin and limit
  drawn around its own from the seed's SplitMix64 stream and scaled by λ to the class. The
  class is read from the link masses: class = (boom + arm + bucket) × 1.5 t / 299.2 kg, the
  PC05's ratio (a front linkage of about a fifth of the operating mass). A cylinder on the
  other side of its joint, and the four-bar assembled the other way, are reflections that
  keep the pin-to-pin lengths over the joint range. Cylinders, hydraulics, gains and CAN
  ranges are sized as `excavator new` sizes them.
- **The conventions.** The same machine is then written with the seed's axis signs (limits
  negated and swapped), turned body frames (their points turned back; a turned bucket frame
  gives the tip a z offset), angle offsets that move joint ranges across ±π/2, the base
  frame's points moved by its height, URDF names. The generator reads the spec back and
  checks that it is the same machine (tip, cylinder lengths, D, G, moment arms at 24 poses),
  that it passes `excavator check`, and that it exercises what the seed asked; a draw that
  fails the check is drawn again from the same stream (at most {draws} draws).
- **The base height.** A seed whose base frame is above or below the ground writes its
  linkage (the boom foot and the base's pins) in that frame and says how high it is with
  `linkage.base_height`; the model's frame is then on the ground, so the check above holds
  the written machine to the canonical one in the same frame.

## Coverage

{checklist}
## The seeds

b, a, k: boom, arm, bucket. ccw/cw: extension turns the joint counterclockwise/clockwise
seen from the machine's left side; push/pull: how the cylinder holds the machine against
gravity at its worst pose.

{table}",
        draws = design::MAX_DRAWS,
    )
}
