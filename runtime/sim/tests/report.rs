//! Scenarios, perturbations and what a run leaves behind (figures, CSV, summary).

use std::path::Path;

use excavator_model::ReferenceModel;
use excavator_sim::report::{csv, metrics, plots, tables};
use excavator_sim::scenario::{self, Perturbation, Scenario, ScenarioError};
use excavator_spec::ir::MachineSpec;

fn pc05() -> MachineSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&path, "machine-specs/pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

#[test]
fn perturbations_parse_print_and_scale_the_plant() {
    let p = Perturbation::parse("mass=+20%, valve-gain=-10%,bulk-modulus=-30%").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.to_string(), "mass=+20%,bulk-modulus=-30%,valve-gain=-10%");
    assert_eq!(Perturbation::parse(&p.to_string()), Ok(p));
    assert_eq!(Perturbation::parse(""), Ok(Perturbation::default()));
    assert_eq!(Perturbation::default().to_string(), "none");
    for bad in ["mass", "mass=20", "mass=lots%", "mass=-100%", "mass=inf%", "weight=+1%", "mass=nan%", "mass=1e300%"] {
        assert!(Perturbation::parse(bad).is_err(), "{bad} parsed");
    }
    // Numbers (issue 18, class 2): a change that makes another machine is refused by name.
    let e = Perturbation::parse("mass=+1001%").err().unwrap_or_default();
    assert!(e.contains("at most +1000 %"), "{e}");
    assert!(Perturbation::parse("mass=+1000%").is_ok());
    let spec = pc05();
    let q = p.apply(&spec);
    assert!((q.linkage.links[0].mass - 1.2 * spec.linkage.links[0].mass).abs() < 1e-9);
    assert!((q.cylinders[1].moving_mass - 1.2 * spec.cylinders[1].moving_mass).abs() < 1e-9);
    assert!((q.cylinders[2].valve.flow_gain - 0.9 * spec.cylinders[2].valve.flow_gain).abs() < 1e-20);
    assert!((q.hydraulics.bulk_modulus - 0.7 * spec.hydraulics.bulk_modulus).abs() < 1e-3);
    assert_eq!(q.linkage.links[0].pitch_inertia, spec.linkage.links[0].pitch_inertia);
    assert_eq!(q.cylinders[0].friction, spec.cylinders[0].friction);
}

#[test]
fn the_perturbation_reaches_the_plant_and_not_the_controller() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let nominal = Scenario { duration: Some(2.0), ..Scenario::default() };
    let perturbation = Perturbation { mass: 0.3, ..Perturbation::default() };
    let heavy = Scenario { perturbation, ..nominal.clone() };
    let a = scenario::prepare(&model, &spec, &nominal).unwrap_or_else(|e| panic!("{e}"));
    let b = scenario::prepare(&model, &spec, &heavy).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        (b.plant.parameters.cylinders[0].moving_mass / a.plant.parameters.cylinders[0].moving_mass - 1.3).abs() < 1e-12
    );
    assert_eq!(a.gains, b.gains);
    let ra = scenario::simulate(&model, &spec, &nominal, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let rb = scenario::simulate(&model, &spec, &heavy, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(ra.samples != rb.samples);
}

#[test]
fn bad_settings_and_unknown_tasks_are_errors_not_panics() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let cases = [
        Scenario { duration: Some(-1.0), ..Scenario::default() },
        Scenario { duration: Some(f64::NAN), ..Scenario::default() },
        Scenario { plant_step: Some(0.0), ..Scenario::default() },
    ];
    for s in &cases {
        assert!(matches!(scenario::prepare(&model, &spec, s), Err(ScenarioError::Settings(_))), "{s:?}");
    }
    let e = scenario::prepare(&model, &spec, &Scenario { task: "swim".into(), ..Scenario::default() });
    assert!(matches!(&e, Err(ScenarioError::Task(t)) if t.message.contains("no task is called \"swim\"")));
}

#[test]
fn figures_csv_and_tables_show_what_they_say() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let rec = scenario::simulate(&model, &spec, &Scenario { duration: Some(4.0), ..Scenario::default() }, |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let figures = plots::figures(&rec);
    let names: Vec<&str> = figures.iter().map(|f| f.name).collect();
    assert_eq!(
        names,
        [
            "fig05_digging_contact",
            "fig06_digging_trajectory",
            "fig07_arm_cylinder",
            "fig11_joint_angles",
            "fig12_bucket_ram_force"
        ]
    );
    let fig7 = &figures[2];
    let labels: Vec<&str> = fig7.panels[0].series.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(labels, ["reference y_r", "actual y"]);
    assert!(fig7.panels[0].series[0].reference && !fig7.panels[0].series[1].reference);
    assert_eq!(fig7.panels[1].y_label, "voltage [V]");
    // Fig. 5 is the window around the first contact.
    let contact = rec.samples.iter().find(|s| s.contact.depth > 0.0).map(|s| s.time).unwrap_or(f64::NAN);
    let window = &figures[0].panels[0].series[0].points;
    assert!(window[0].0 >= contact - 1.51 && window[0].0 <= contact - 1.49, "{} vs {contact}", window[0].0);
    // A free-space run has no contact figure.
    let free = Scenario { task: "free".into(), soil: None, duration: Some(2.0), ..Scenario::default() };
    let rec_free = scenario::simulate(&model, &spec, &free, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(plots::figures(&rec_free).iter().all(|f| f.name != "fig05_digging_contact"));
    assert!(metrics::summarize(&rec_free).transient.is_none());

    let mut text = Vec::new();
    let rows = csv::write(&rec, &mut text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(rows, 400);
    let text = String::from_utf8(text).unwrap_or_else(|e| panic!("{e}"));
    // The CSV keeps every digit: a value read back is the value recorded.
    let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
    let column = header.iter().position(|h| *h == "ram_force_arm [N]").unwrap_or_else(|| panic!("{header:?}"));
    let row: Vec<&str> = text.lines().nth(11).unwrap_or_default().split(',').collect();
    let value: f64 = row[column].parse().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(value, rec.samples[100].ram_forces[1]);

    let summary = metrics::summarize(&rec);
    let table = tables::comparison(&[("a".into(), summary), ("b".into(), metrics::summarize(&rec_free))]);
    assert!(table.lines().next().unwrap_or_default().contains("a"));
    let contact_row = table.lines().find(|l| l.starts_with("first contact")).unwrap_or_default();
    assert!(contact_row.contains("no contact"), "{contact_row}");
}
