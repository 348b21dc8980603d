//! The working-range diagram of every built-in machine has what a datasheet's has: the
//! ground, the tip's envelope reaching the figures, the machine at three poses, and a
//! dimension line per ISO 7135 figure labelled with its value; and it renders as PNG and
//! SVG.

use std::path::Path;

use excavator_control::Machine;
use excavator_control::Vector3;
use excavator_model::ReferenceModel;
use excavator_model::working_range::working_range;
use excavator_sim::report::{diagram, plots};

#[test]
fn every_built_in_machines_diagram_has_its_elements_and_renders() {
    for name in ["pc05", "mini", "large"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../machine-specs/{name}.yaml"));
        let spec = excavator_spec::load(&path, name).unwrap_or_else(|d| panic!("{d}")).spec;
        let model = ReferenceModel::new(&spec);
        let range = working_range(&model);
        let figure = diagram::diagram(&model, name, &range);
        let series = &figure.panels[0].series;
        let labelled = |prefix: &str| {
            series.iter().find(|s| s.label.starts_with(prefix)).unwrap_or_else(|| panic!("{name}: no {prefix:?}"))
        };
        // The machine: the link polyline and three cylinders (and a four-bar) per pose.
        let parts = series.iter().filter(|s| s.label.is_empty()).count();
        assert!(parts >= 3 * 4, "{name}: {parts} machine parts");
        let ground = labelled("ground");
        assert!(ground.points.iter().all(|p| p.1 == 0.0), "{name}: the ground is not at z = 0");
        let envelope = labelled("outer envelope");
        assert_eq!(envelope.points.first(), envelope.points.last(), "{name}: the envelope is not closed");
        // The envelope's sampled extremes come within 2 % of the reach of the optimised ones.
        let reach = range.max_digging_reach.value;
        let x_max = envelope.points.iter().map(|p| p.0).fold(f64::MIN, f64::max);
        let z_min = envelope.points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!((x_max - reach).abs() < 0.02 * reach, "{name}: envelope reaches {x_max} against {reach}");
        let depth = range.max_digging_depth.value;
        assert!((-z_min - depth).abs() < 0.02 * reach, "{name}: envelope depth {} against {depth}", -z_min);
        for (label, value) in [
            ("max digging reach", range.max_digging_reach.value),
            ("max reach at ground", range.max_reach_at_ground.value),
            ("max digging depth", range.max_digging_depth.value),
            ("max cutting height", range.max_cutting_height.value),
            ("max dumping height", range.max_dumping_height.value),
        ] {
            let line = labelled(label);
            assert_eq!(line.label, format!("{label} {value:.2} m"), "{name}");
            assert!(line.reference, "{name}: {label} is not a dimension line");
            let length = (line.points[1].0 - line.points[0].0).hypot(line.points[1].1 - line.points[0].1);
            let expected = if label.contains("reach") {
                let t = model.tip_pose(&Vector3::from(range.max_digging_reach.pose));
                if label.contains("ground") { value } else { t[0] }
            } else {
                value
            };
            assert!((length - expected).abs() < 1e-9 * reach.max(1.0), "{name}: {label} drawn {length} m long");
        }
        let drawn = plots::render_sized(&figure, (1100, 900)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let png = drawn.iter().find(|(f, _)| f.ends_with(".png")).map(|(_, b)| b).unwrap_or_else(|| panic!("no png"));
        assert!(png.starts_with(b"\x89PNG"), "{name}: not a PNG");
        let svg = drawn.iter().find(|(f, _)| f.ends_with(".svg")).map(|(_, b)| b).unwrap_or_else(|| panic!("no svg"));
        let svg = String::from_utf8_lossy(svg);
        assert!(svg.starts_with("<svg") && svg.contains("max digging depth"), "{name}: the SVG lacks its labels");
    }
}
