//! `plant.yaml` is the perturbed plant: loaded back, it is the spec `Perturbation::apply`
//! makes, for a YAML linkage and for a URDF's (whose inertials the sidecar then replaces).

use std::path::Path;

use excavator_sim::plant_spec::plant_yaml;
use excavator_sim::scenario::Perturbation;
use excavator_spec::{LoadedSpec, MachineSpec, SourceFile};

fn specs() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn assert_same_plant(got: &MachineSpec, want: &MachineSpec) {
    for (g, w) in got.linkage.links.iter().zip(&want.linkage.links) {
        assert!(close(g.mass, w.mass) && close(g.pitch_inertia, w.pitch_inertia), "{g:?} against {w:?}");
        assert!(close(g.centre_of_mass[0], w.centre_of_mass[0]) && close(g.centre_of_mass[1], w.centre_of_mass[1]));
    }
    for (g, w) in got.cylinders.iter().zip(&want.cylinders) {
        assert!(close(g.moving_mass, w.moving_mass), "moving mass {} against {}", g.moving_mass, w.moving_mass);
        assert!(close(g.friction.coulomb, w.friction.coulomb) && close(g.friction.viscous, w.friction.viscous));
        assert!(close(g.friction.breakaway, w.friction.breakaway));
        assert!(close(g.valve.flow_gain, w.valve.flow_gain), "K {} against {}", g.valve.flow_gain, w.valve.flow_gain);
    }
    assert!(close(got.hydraulics.bulk_modulus, want.hydraulics.bulk_modulus));
}

fn perturbation() -> Perturbation {
    Perturbation::parse("mass=+20%,inertia=-10%,friction=+50%,bulk-modulus=-30%,valve-gain=+100%").unwrap()
}

#[test]
fn the_plant_yaml_of_a_yaml_linkage_is_the_perturbed_spec() {
    let loaded = excavator_spec::load(&specs().join("pc05.yaml"), "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    let p = perturbation();
    let text = plant_yaml(&loaded, &p, None).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        text.contains("    mass: 198.84 kg                     # plant: mass +20%, inertia -10%, was 165.7 kg. DER"),
        "the boom's mass is rewritten in place, its comment kept:\n{text}"
    );
    assert!(text.contains("was 165.7 kg. DER: 227.343 kg (§2.2) × λ³"), "{text}");
    let plant = excavator_spec::load_source(SourceFile::in_memory("plant.yaml", specs().join("plant.yaml"), text))
        .unwrap_or_else(|d| panic!("{d}"));
    assert_same_plant(&plant.spec, &p.apply(&loaded.spec));
}

#[test]
fn the_plant_yaml_of_a_urdf_linkage_gives_the_inertias_in_the_sidecar() {
    let loaded: LoadedSpec =
        excavator_spec::load(&specs().join("mini.yaml"), "mini.yaml").unwrap_or_else(|d| panic!("{d}"));
    let p = perturbation();
    let text = plant_yaml(&loaded, &p, Some("plant.urdf")).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        text.contains(
            "  inertias:  # plant: mass +20%, inertia -10%; these replace the URDF's inertials\n    boom: { mass: "
        ),
        "{text}"
    );
    assert!(text.contains("  urdf: plant.urdf"), "{text}");
    let dir = specs().join("__plant");
    let urdf = std::fs::read_to_string(specs().join("mini.urdf")).unwrap();
    let companion = SourceFile::in_memory("plant.urdf", dir.join("plant.urdf"), urdf);
    let plant = excavator_spec::load_source_with(
        SourceFile::in_memory("plant.yaml", dir.join("plant.yaml"), text),
        &[companion],
    )
    .unwrap_or_else(|d| panic!("{d}"));
    assert_same_plant(&plant.spec, &p.apply(&loaded.spec));
}

#[test]
fn no_perturbation_leaves_the_spec_as_it_was() {
    let loaded = excavator_spec::load(&specs().join("pc05.yaml"), "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(plant_yaml(&loaded, &Perturbation::default(), None).unwrap(), loaded.source.text);
}

/// A scenario's own plant spec is the plant: the run against `--perturb`'s spec given as
/// the plant is the perturbed run, sample for sample.
#[test]
fn a_plant_spec_of_its_own_is_what_the_controller_drives() {
    use excavator_model::ReferenceModel;
    use excavator_sim::scenario::{Scenario, simulate};
    let loaded = excavator_spec::load(&specs().join("pc05.yaml"), "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    let model = ReferenceModel::new(&loaded.spec);
    let p = Perturbation { mass: 0.2, friction: 0.5, ..Perturbation::default() };
    let perturbed = Scenario { duration: Some(1.0), perturbation: p, ..Scenario::default() };
    let own_plant =
        Scenario { duration: Some(1.0), plant: Some(Box::new(p.apply(&loaded.spec))), ..Scenario::default() };
    let a = simulate(&model, &loaded.spec, &perturbed, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let b = simulate(&model, &loaded.spec, &own_plant, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!((x.joint_angles, x.head_pressures), (y.joint_angles, y.head_pressures), "at {} s", x.time);
    }
    let nominal = simulate(&model, &loaded.spec, &Scenario { duration: Some(1.0), ..Scenario::default() }, |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let last = |r: &excavator_sim::run::Recording| r.samples.last().map(|s| s.head_pressures[0]);
    assert_ne!(last(&nominal), last(&b), "the plant spec changed nothing");
}
