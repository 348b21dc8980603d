//! The spec of the plant a perturbed run really simulated (`plant.yaml` beside its
//! outputs), so that an identification from the run can be scored against what the plant
//! was (issue 22). Written as the user's spec with the perturbed numbers rewritten in place,
//! comments kept, each changed line saying so.

use excavator_spec::LoadedSpec;
use excavator_spec::edit::{self, BODIES, Change, Edit};

use crate::scenario::Perturbation;

/// The spec text of `loaded` perturbed by `p`. `urdf` renames the URDF the linkage is read
/// from (the caller writes a copy of it beside the result).
pub fn plant_yaml(loaded: &LoadedSpec, p: &Perturbation, urdf: Option<&str>) -> Result<String, String> {
    let note = |changes: &[(&str, f64)]| {
        let parts: Vec<String> =
            changes.iter().filter(|c| c.1 != 0.0).map(|(n, v)| format!("{n} {:+}%", v * 100.0)).collect();
        format!("plant: {}", parts.join(", "))
    };
    let perturbed = p.apply(&loaded.spec);
    let links_note = note(&[("mass", p.mass), ("inertia", p.inertia)]);
    let (mut edits, insertions) = edit::link_inertias(loaded, &perturbed.linkage.links, 10, &links_note)?;
    let mut scale = |path: String, change: f64, name: &str| {
        if change != 0.0 && loaded.index.contains(&path) {
            edits.push(Edit { path, change: Change::Scale(1.0 + change), note: note(&[(name, change)]) });
        }
    };
    for c in BODIES {
        scale(format!("cylinders.{c}.moving_mass"), p.mass, "mass");
        for f in ["coulomb", "viscous", "breakaway"] {
            scale(format!("cylinders.{c}.friction.{f}"), p.friction, "friction");
        }
    }
    // K ∝ the rated flow at a fixed rated pressure drop and voltage.
    for valve in ["hydraulics.valve".to_owned()].into_iter().chain(BODIES.map(|c| format!("cylinders.{c}.valve"))) {
        let gain = format!("{valve}.flow_gain");
        let key = if loaded.index.contains(&gain) { gain } else { format!("{valve}.rated_flow") };
        scale(key, p.valve_gain, "valve gain");
    }
    scale("hydraulics.bulk_modulus".into(), p.bulk_modulus, "bulk modulus");
    if let Some(name) = urdf.filter(|_| loaded.index.contains("linkage.urdf")) {
        edits.push(Edit { path: "linkage.urdf".into(), change: Change::Text(name.to_owned()), note: "a copy".into() });
    }
    edit::apply(&loaded.source.text, &edits, &insertions)
}
