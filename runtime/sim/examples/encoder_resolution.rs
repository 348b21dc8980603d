//! How the encoders' resolution shows in the valves: PC05 digging under impedance control
//! with 12-bit encoders spanning each joint's range (the default) against 12 bits per full
//! turn, and against ideal encoders. `cargo run --release -p excavator-sim --example
//! encoder_resolution`; the numbers are in docs/results.md.

use std::path::Path;

use excavator_model::ReferenceModel;
use excavator_sim::report::metrics::summarize;
use excavator_sim::scenario::{Scenario, simulate};
use excavator_sim::sensors::SensorModel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "machine-specs/pc05.yaml").map_err(|d| d.to_string())?.spec;
    let model = ReferenceModel::new(&spec);
    let cases = [
        ("12 bits over the joint range", SensorModel::default()),
        ("12 bits per full turn", SensorModel { encoder_spans_joint_range: false, ..SensorModel::default() }),
        ("30 bits (ideal)", SensorModel { encoder_bits: 30, ..SensorModel::default() }),
    ];
    println!("encoders                        valve RMS boom/arm/bucket [V]  in-soil RMS tip error [mm]");
    for (name, sensors) in cases {
        let rec = simulate(&model, &spec, &Scenario { sensors, ..Scenario::default() }, |_| {})?;
        let s = summarize(&rec);
        println!(
            "{name:<31} {:.2} / {:.2} / {:.2}             {:.1}",
            s.valve_rms[0],
            s.valve_rms[1],
            s.valve_rms[2],
            s.contact.rms * 1e3
        );
    }
    Ok(())
}
