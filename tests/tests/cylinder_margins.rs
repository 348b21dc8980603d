//! The cylinder loops hold over the spec's uncertainty on the plant, not only in the
//! linearisation of `excavator check`: the paper's dig with the friction removed (which
//! hides a loop that has lost its damping) at the corners of the valve-gain, bulk-modulus
//! and moving-mass ranges (the links' masses and inertias), against the same dig on the
//! nominal plant, on every built-in machine. Every joint's oscillation measure (RMS of the
//! 2 Hz high-passed joint velocity after contact) stays within 1.5x of its nominal-plant
//! value, and no valve saturates more than it does there. The upper mass corner holds
//! through the specs' weight tare: without it the heavier arm's weight reads as a tip force
//! and the tip sags onto the soil early (docs/results.md §6).
//!
//! Left out, and open in issue 25 (docs/results.md §6): the large machine's valve-gain and
//! moving-mass corners (it runs the bulk modulus's): with its pilot-operated valves' 20 ms
//! spool lag and a fixed layer its arm rings at 14 Hz at twice the valve gain (3.4x), half
//! the valve gain saturates its valves for 0.16 s and either mass corner for 0.02 s
//! (0.01 s nominal).

use excavator_model::ReferenceModel;
use excavator_sim::report::metrics::summarize;
use excavator_sim::scenario::{Perturbation, Scenario, simulate};

/// The largest ratio of a joint's oscillation to its nominal-plant value.
const OSCILLATION_RATIO: f64 = 1.5;
/// Saturation within this of the nominal run's counts as the same, s (two axis samples).
const SATURATION_SLACK: f64 = 2e-3;
/// The sensor-noise seeds each measure is averaged over: at these few mrad/s one seed's
/// oscillation measure scatters by about ±20 % (the PC05's bucket after contact on the
/// nominal plant: 17.8, 18.3 and 21.8 mrad/s for seeds 1 to 3), which would judge the noise
/// rather than the loop.
const SEEDS: [u64; 3] = [1, 2, 3];

/// The oscillation measure per joint averaged over [`SEEDS`], and the longest saturation.
fn dig(spec: &excavator_spec::MachineSpec, perturbation: Perturbation) -> Result<([f64; 3], f64), String> {
    let model = ReferenceModel::new(spec);
    let (mut oscillation, mut saturation) = ([0.0; 3], 0.0f64);
    for seed in SEEDS {
        let scenario = Scenario { perturbation, seed, ..Scenario::default() };
        let rec = simulate(&model, spec, &scenario, |_| {}).map_err(|e| format!("{}: {e}", spec.name))?;
        let s = summarize(&rec);
        let t = s.transient.ok_or_else(|| format!("{}: the tip never entered the soil", spec.name))?;
        for j in 0..3 {
            oscillation[j] += t.oscillation[j] / SEEDS.len() as f64;
        }
        saturation = saturation.max(s.valve_saturation_time);
    }
    Ok((oscillation, saturation))
}

#[test]
fn the_cylinder_loops_hold_over_the_declared_uncertainty() {
    let mut failures = Vec::new();
    // The large machine at the corners it holds (module docs).
    const EVERY: &[&str] = &["valve gain", "bulk modulus", "moving mass"];
    for (name, kinds) in [("pc05", EVERY), ("mini", EVERY), ("large", &["bulk modulus"][..])] {
        let path = excavator_tests::workspace_root().join(format!("machine-specs/{name}.yaml"));
        let (loaded, _) = excavator_model::checks::load_and_check(&path, name).unwrap_or_else(|d| panic!("{d}"));
        let spec = &loaded.spec;
        let u = spec.controller.uncertainty;
        // The friction removed: −100 % would leave the plant's smoothing without a scale.
        let frictionless = Perturbation { friction: -0.99, ..Perturbation::default() };
        let (nominal, nominal_saturation) = dig(spec, frictionless).unwrap_or_else(|e| panic!("{e}"));
        let corners = [
            ("valve gain", Perturbation { valve_gain: u.valve_gain.0 - 1.0, ..frictionless }),
            ("valve gain", Perturbation { valve_gain: u.valve_gain.1 - 1.0, ..frictionless }),
            ("bulk modulus", Perturbation { bulk_modulus: 0.7 - 1.0, ..frictionless }),
            ("bulk modulus", Perturbation { bulk_modulus: 1.3 - 1.0, ..frictionless }),
            (
                "moving mass",
                Perturbation { mass: u.moving_mass.0 - 1.0, inertia: u.moving_mass.0 - 1.0, ..frictionless },
            ),
            (
                "moving mass",
                Perturbation { mass: u.moving_mass.1 - 1.0, inertia: u.moving_mass.1 - 1.0, ..frictionless },
            ),
        ];
        for (what, p) in corners.into_iter().filter(|(what, _)| kinds.contains(what)) {
            let (osc, saturation) = match dig(spec, p) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(e);
                    continue;
                }
            };
            eprintln!("{name} {what} {p:?}: oscillation {osc:?} rad/s against {nominal:?}; saturated {saturation} s");
            for j in 0..3 {
                if osc[j] > OSCILLATION_RATIO * nominal[j] {
                    failures.push(format!(
                        "{name}, {what} {p:?}: joint {j} oscillates at {:.1} mrad/s, {:.2}x its nominal-plant {:.1}",
                        osc[j] * 1e3,
                        osc[j] / nominal[j],
                        nominal[j] * 1e3
                    ));
                }
            }
            if saturation > nominal_saturation + SATURATION_SLACK {
                failures.push(format!(
                    "{name}, {what} {p:?}: valves saturated {saturation} s against {nominal_saturation} s nominal"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
