//! The datasheet figures' optimiser against brute force on a fine grid, on every built-in
//! machine: each figure at least the grid's best (the grid's points are inside the box, so
//! a true maximum cannot be below them) and within 1 % of the machine's reach above it (a
//! figure far above every grid point would be a broken constraint, not a better optimum);
//! the constrained figures' poses satisfy their constraint.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::working_range::{Figure, digging_forces, working_range};
use nalgebra::Vector3;

/// Grid points a joint of the brute force.
const GRID: usize = 61;
/// Grid points a joint for the two free joints of a constrained figure.
const CONSTRAINED_GRID: usize = 101;
/// Scan points along the joint a constraint is solved for.
const SCAN: usize = 801;

fn model(name: &str) -> ReferenceModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../machine-specs/{name}.yaml"));
    let loaded = excavator_spec::load(&path, name).unwrap_or_else(|d| panic!("{d}"));
    ReferenceModel::new(&loaded.spec)
}

/// Every grid pose of the box, with joints in `held` at the given angle.
fn grid(m: &ReferenceModel, held: [Option<f64>; 3]) -> Vec<[f64; 3]> {
    let l = m.limits();
    let axis = |i: usize| -> Vec<f64> {
        match held[i] {
            Some(a) => vec![a],
            None => (0..GRID).map(|k| l.lower[i] + (l.upper[i] - l.lower[i]) * k as f64 / (GRID - 1) as f64).collect(),
        }
    };
    let mut out = Vec::new();
    for &a in &axis(0) {
        for &b in &axis(1) {
            for &c in &axis(2) {
                out.push([a, b, c]);
            }
        }
    }
    out
}

fn tip(m: &ReferenceModel, q: [f64; 3]) -> Vector3<f64> {
    m.tip_pose(&Vector3::from(q))
}

/// The best `objective` with `constraint` = 0: joint `solved` scanned on every grid pose of
/// the other two, each sign change's root interpolated linearly.
fn constrained(
    m: &ReferenceModel,
    solved: usize,
    constraint: impl Fn([f64; 3]) -> f64,
    objective: impl Fn([f64; 3]) -> Option<f64>,
) -> f64 {
    let l = m.limits();
    let at = |i: usize, k: usize, n: usize| l.lower[i] + (l.upper[i] - l.lower[i]) * k as f64 / (n - 1) as f64;
    let free: Vec<usize> = (0..3).filter(|&i| i != solved).collect();
    let mut best = f64::NEG_INFINITY;
    for a in 0..CONSTRAINED_GRID {
        for b in 0..CONSTRAINED_GRID {
            let mut q = [0.0; 3];
            q[free[0]] = at(free[0], a, CONSTRAINED_GRID);
            q[free[1]] = at(free[1], b, CONSTRAINED_GRID);
            let mut previous: Option<(f64, f64)> = None;
            for k in 0..SCAN {
                q[solved] = at(solved, k, SCAN);
                let g = constraint(q);
                if let Some((x0, g0)) = previous
                    && g0 * g <= 0.0
                    && g0 != g
                {
                    let mut root = q;
                    root[solved] = x0 + (q[solved] - x0) * g0 / (g0 - g);
                    if let Some(v) = objective(root) {
                        best = best.max(v);
                    }
                }
                previous = Some((q[solved], g));
            }
        }
    }
    best
}

fn best(poses: &[[f64; 3]], f: impl Fn([f64; 3]) -> Option<f64>) -> f64 {
    poses.iter().filter_map(|&q| f(q)).fold(f64::NEG_INFINITY, f64::max)
}

fn compare(failures: &mut Vec<String>, name: &str, what: &str, figure: Figure, grid_best: f64, scale: f64) {
    let ok = figure.value >= grid_best - 1e-12 * scale && figure.value <= grid_best + 0.01 * scale;
    eprintln!("{name} {what}: {} against the grid's {grid_best}", figure.value);
    if !ok {
        failures.push(format!("{name} {what}: {} against the grid's {grid_best} (scale {scale})", figure.value));
    }
}

#[test]
fn the_optimiser_finds_every_figure_at_least_as_well_as_a_fine_grid() {
    let mut failures = Vec::new();
    for name in ["pc05", "mini", "large"] {
        let m = model(name);
        let range = working_range(&m);
        let all = grid(&m, [None; 3]);
        let reach = range.max_digging_reach.value;
        compare(&mut failures, name, "reach", range.max_digging_reach, best(&all, |q| Some(tip(&m, q)[0])), reach);
        compare(&mut failures, name, "depth", range.max_digging_depth, best(&all, |q| Some(-tip(&m, q)[1])), reach);
        compare(&mut failures, name, "height", range.max_cutting_height, best(&all, |q| Some(tip(&m, q)[1])), reach);
        // On the ground: the boom scanned for z = 0 on every grid pose of arm and bucket,
        // the root interpolated linearly between scan points.
        let ground = constrained(&m, 0, |q| tip(&m, q)[1], |q| Some(tip(&m, q)[0]));
        compare(&mut failures, name, "reach at ground", range.max_reach_at_ground, ground, reach);
        let z = tip(&m, range.max_reach_at_ground.pose)[1];
        if z.abs() > 1e-9 {
            failures.push(format!("{name}: the reach at ground's pose has the tip at z = {z} m"));
        }
        let wall = range.max_vertical_wall_depth.unwrap_or_else(|| panic!("{name}: no vertical arm"));
        let offset = |q: [f64; 3]| {
            let f = m.frames(&Vector3::from(q));
            f.joint[2][0] - f.joint[1][0]
        };
        let below = |q: [f64; 3]| {
            let f = m.frames(&Vector3::from(q));
            (f.joint[2][1] < f.joint[1][1]).then(|| -tip(&m, q)[1])
        };
        let vertical = constrained(&m, 1, offset, below);
        compare(&mut failures, name, "vertical wall depth", wall, vertical, reach);
        let f = m.frames(&Vector3::from(wall.pose));
        if (f.joint[2][0] - f.joint[1][0]).abs() > 1e-9 {
            failures
                .push(format!("{name}: the vertical wall's arm is {} m off vertical", f.joint[2][0] - f.joint[1][0]));
        }
        let mut dumping = f64::NEG_INFINITY;
        for boom_arm in grid(&m, [None, None, Some(0.0)]) {
            let lowest = grid(&m, [Some(boom_arm[0]), Some(boom_arm[1]), None])
                .into_iter()
                .map(|q| tip(&m, q)[1])
                .fold(f64::INFINITY, f64::min);
            dumping = dumping.max(lowest);
        }
        // The brute force's least over 61 bucket angles lies above the true least by up to
        // the tip's sag over half a step, inside the 1 %.
        compare(&mut failures, name, "dumping height", range.max_dumping_height, dumping - 0.005 * reach, reach);
        // The forces along their joints: the optimiser against 4 001 samples of the angle.
        let forces = digging_forces(&m);
        for (what, figure, joint) in
            [("bucket force", forces.bucket_digging_force, 2), ("arm force", forces.arm_digging_force, 1)]
        {
            let l = m.limits();
            let fine = (0..4001).map(|k| {
                let mut q = figure.pose;
                q[joint] = l.lower[joint] + (l.upper[joint] - l.lower[joint]) * k as f64 / 4000.0;
                q
            });
            let force_at = |q: [f64; 3]| {
                let mut g = excavator_model::working_range::digging_force_at(&m, joint, q);
                if !g.is_finite() {
                    g = f64::NEG_INFINITY;
                }
                g
            };
            let grid_best = fine.map(force_at).fold(f64::NEG_INFINITY, f64::max);
            compare(&mut failures, name, what, figure, grid_best, figure.value);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_pc05s_arm_force_is_its_specs_estimate() {
    // pc05.yaml sizes the arm cylinder for an arm digging force of about 7-8 kN (EST,
    // parameter notes §1.2): the figure is that, from the pins and the relief pressure.
    let f = digging_forces(&model("pc05")).arm_digging_force.value;
    assert!((7e3..8e3).contains(&f), "arm digging force {f} N");
}

/// A `datasheet:` that the linkage meets passes `check`; one figure 2 % off fails it at that
/// figure's key, and only there.
#[test]
fn a_datasheet_is_met_within_its_tolerance_and_a_figure_off_fails_at_its_key() {
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let text = std::fs::read_to_string(&base).unwrap_or_else(|e| panic!("{e}"));
    let m = model("pc05");
    let (range, forces) = (working_range(&m), digging_forces(&m));
    let spec_with = |depth_factor: f64| {
        let sheet = format!(
            "\ndatasheet:\n  source: \"test: the linkage's own figures\"\n  tolerance: 1 %\n  max_digging_reach: {} m\n  max_digging_depth: {} m\n  max_dumping_height: {} m\n  arm_digging_force: {} N\n\ncan:\n",
            range.max_digging_reach.value,
            range.max_digging_depth.value * depth_factor,
            range.max_dumping_height.value,
            forces.arm_digging_force.value
        );
        let dir = std::env::temp_dir().join(format!("excavator-datasheet-{}-{depth_factor}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let path = dir.join("pc05.yaml");
        std::fs::write(&path, text.replacen("\ncan:\n", &sheet, 1)).unwrap_or_else(|e| panic!("{e}"));
        path
    };
    let met = spec_with(1.0);
    if let Err(d) = excavator_model::checks::load_and_check(&met, "met.yaml") {
        panic!("the linkage's own figures fail: {d}");
    }
    let off = spec_with(1.02);
    match excavator_model::checks::load_and_check(&off, "off.yaml") {
        Ok(_) => panic!("a depth 2 % off passes a 1 % tolerance"),
        Err(d) => {
            let text = d.to_string();
            assert!(text.contains("datasheet.max_digging_depth:"), "{text}");
            assert_eq!(text.matches("datasheet.").count(), 1, "{text}");
        }
    }
}
