//! `excavator urdf`: the exported URDF parses with urdf-rs, and a spec that takes its
//! linkage from that URDF is the same machine (same D, C, G, J, tip and cylinder maps).

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::checks::validate;
use nalgebra::Vector3;

#[test]
fn the_exported_urdf_is_the_same_machine() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let yaml = std::fs::read_to_string(root.join("machine-specs/pc05.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let loaded =
        excavator_spec::load(&root.join("machine-specs/pc05.yaml"), "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    let margins = validate(&loaded).unwrap_or_else(|d| panic!("{d}"));
    let text = excavator_model::urdf_export::urdf(&loaded.spec, &margins.moment_arm);

    let robot = urdf_rs::read_from_string(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(robot.joints.len(), 4);
    assert!(robot.links.iter().any(|l| l.name == "bucket_tip"));

    // The same spec with its linkage section replaced by the URDF.
    let dir = std::env::temp_dir().join(format!("excavator-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(dir.join("pc05.urdf"), &text).unwrap_or_else(|e| panic!("{e}"));
    let start = yaml.find("\nlinkage:\n").unwrap_or_else(|| panic!("no linkage section"));
    let end = yaml.find("\ncylinders:\n").unwrap_or_else(|| panic!("no cylinders section"));
    let sidecar = format!(
        "{}\nlinkage:\n  urdf: pc05.urdf\n  joints: {{ boom: boom_joint, arm: arm_joint, bucket: bucket_joint }}\n  tip_frame: bucket_tip\n{}",
        &yaml[..start],
        &yaml[end..]
    );
    std::fs::write(dir.join("pc05_urdf.yaml"), sidecar).unwrap_or_else(|e| panic!("{e}"));
    let from_urdf =
        excavator_spec::load(&dir.join("pc05_urdf.yaml"), "pc05_urdf.yaml").unwrap_or_else(|d| panic!("{d}"));
    validate(&from_urdf).unwrap_or_else(|d| panic!("{d}"));
    let _ = std::fs::remove_dir_all(&dir);

    let (a, b) = (ReferenceModel::new(&loaded.spec), ReferenceModel::new(&from_urdf.spec));
    let l = a.limits();
    for k in 0..50 {
        let f = |i: usize| ((k * (i + 3) * 7919) % 101) as f64 / 100.0;
        let q = Vector3::from_fn(|i, _| l.lower[i] + f(i) * (l.upper[i] - l.lower[i]));
        let qd = Vector3::new(0.3, -0.7, 1.1);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0);
        let pairs = [
            (a.inertia_matrix(&q), b.inertia_matrix(&q)),
            (a.coriolis_matrix(&q, &qd), b.coriolis_matrix(&q, &qd)),
            (a.jacobian(&q), b.jacobian(&q)),
        ];
        for (x, y) in pairs {
            assert!(x.iter().zip(y.iter()).all(|(u, v)| close(*u, *v)), "at {q}: {x} vs {y}");
        }
        let vectors = [
            (a.gravity_vector(&q), b.gravity_vector(&q)),
            (a.tip_pose(&q), b.tip_pose(&q)),
            (a.cylinder_positions(&q), b.cylinder_positions(&q)),
        ];
        for (x, y) in vectors {
            assert!(x.iter().zip(y.iter()).all(|(u, v)| close(*u, *v)), "at {q}: {x} vs {y}");
        }
    }
}
