//! The controller's on-line payload estimate (issue 22's target: within 5 % of the plant's
//! at the end of a dig), on the three built-in machines under impedance and position
//! control, and on a plant 30 % heavier than the spec (the weight tare's case).

use std::path::Path;

use excavator_model::ReferenceModel;
use excavator_sim::report::metrics;
use excavator_sim::run::ControllerKind;
use excavator_sim::scenario::{Perturbation, Scenario, simulate};

#[test]
fn the_payload_is_estimated_within_5_percent_at_the_end_of_a_dig() {
    let heavier = Perturbation { mass: 0.3, inertia: 0.3, ..Perturbation::default() };
    let cases = [
        ("pc05", ControllerKind::Impedance, Perturbation::default()),
        ("pc05", ControllerKind::Position, Perturbation::default()),
        ("pc05", ControllerKind::Impedance, heavier),
        ("mini", ControllerKind::Impedance, Perturbation::default()),
        ("large", ControllerKind::Impedance, Perturbation::default()),
    ];
    for (machine, controller, perturbation) in cases {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../machine-specs/{machine}.yaml"));
        let spec = excavator_spec::load(&path, machine).unwrap_or_else(|d| panic!("{d}")).spec;
        let scenario = Scenario { controller, perturbation, ..Scenario::default() };
        let rec = simulate(&ReferenceModel::new(&spec), &spec, &scenario, |_| {}).unwrap_or_else(|e| panic!("{e}"));
        let s = metrics::summarize(&rec);
        eprintln!(
            "{machine} {controller:?} {perturbation}: payload {:.1} kg, estimated {:.1} kg",
            s.payload, s.payload_estimate
        );
        assert!(s.payload > 0.0, "{machine}: the dig filled nothing");
        let error = s.payload_estimate / s.payload - 1.0;
        assert!(error.abs() < 0.05, "{machine} {controller:?} {perturbation}: {error:+.3}");
    }
}
