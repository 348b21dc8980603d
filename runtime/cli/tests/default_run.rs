//! The default main job's closed loop — PC05 (its generated code) digging sandy loam under
//! impedance control — keeps its summary numbers inside bands. Bands, not exact values: an
//! honest refactor moves the numbers a little; a broken controller or plant moves them a lot.
//! The values when the bands were set are in docs/results.md.

use excavator_sim::report::metrics::summarize;
use excavator_sim::scenario::{Scenario, simulate};

fn within(name: &str, value: f64, low: f64, high: f64) {
    assert!((low..=high).contains(&value), "{name} = {value}, outside its band [{low}, {high}]");
}

#[test]
fn the_default_digging_run_stays_inside_its_bands() {
    let root = excavator_tests::workspace_root();
    let loaded =
        excavator_spec::load(&root.join("machine-specs/pc05.yaml"), "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    let rec = simulate(&pc05::Pc05, &loaded.spec, &Scenario::default(), |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let s = summarize(&rec);
    eprintln!("{s:#?}");
    assert_eq!(rec.samples.len(), 12_000);
    // Set at 51.6 mm, 140.6 mm (free); 160.3 mm, 226.3 mm (in the soil, the target
    // impedance's K_t = 10 kN/m yielding to about 2 kN of soil). With the 0.5 ms plant step
    // and the ziggurat noise (2026-12-14): 50.9, 140.6; 161.7, 226.4 mm; with the 1 ms step
    // and the rigid-body terms held 2 ms from their midpoint (2026-12-17): 50.7, 140.8;
    // 162.0, 226.4 mm; with the cylinders following the sliding reference (2026-12-18):
    // 54.9, 162.9; 162.8, 225.8 mm.
    within("free-motion RMS tip error [m]", s.free.rms, 0.02, 0.08);
    within("free-motion max tip error [m]", s.free.max, 0.05, 0.25);
    within("in-soil RMS tip error [m]", s.contact.rms, 0.10, 0.22);
    within("in-soil max tip error [m]", s.contact.max, 0.15, 0.30);
    let t = s.transient.unwrap_or_else(|| panic!("the tip never entered the soil"));
    within("first contact [s]", t.time, 2.2, 2.8);
    // 2.25 kN: eq. 2 at the depth the compliant tip reaches (the planned 0.2 m gives 3.0 kN).
    within("peak soil force [N]", s.peak_digging_force, 1500.0, 3500.0);
    within("payload [kg]", s.payload, 30.0, 42.5);
    within("hydraulic energy [J]", s.hydraulic_energy, 14e3, 28e3);
    within("valve saturation [s]", s.valve_saturation_time, 0.0, 0.5);
    for (i, u) in s.valve_rms.iter().enumerate() {
        within(&format!("valve {i} RMS voltage [V]"), *u, 0.2, 1.2);
    }
    for (i, a) in t.peak_joint_acceleration.iter().enumerate() {
        within(&format!("joint {i} peak acceleration after contact [rad/s²]"), *a, 0.1, 20.0);
    }
}
