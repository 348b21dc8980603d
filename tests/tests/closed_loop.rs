//! Every machine in `machine-specs/` closes the digging loop: the paper's experiment
//! (impedance control, penetrate–drag–curl, sandy loam) runs to the end for each spec,
//! stays finite, tracks, and fills the bucket. Nothing here names a machine.
//!
//! The bounds are regression bounds, about twice the worst of the machines at the time of
//! writing (`cargo test -p excavator-tests --test closed_loop -- --nocapture` prints the
//! numbers; docs/machines.md has them), in units of each machine's reach so that they hold
//! for any size: before the first contact the tip against its reference, 0.30 % of the reach
//! RMS at most (bound 0.6 %), 0.48 % at most (bound 1 %); from the first contact on, in the
//! soil and out of it, the tip against the target impedance's pose 0.8–1.3 % RMS (bound
//! 2 %), 2.5 % at most (bound 4 %); a full bucket; valves saturated 0.2 s of 12 s at most
//! (bound 5 % of the run) and at most 25 % of their range RMS (bound 35 %: a chattering
//! valve sits near 70 %); and the outer law's sliding function s (eq. 14) converged when
//! the task holds its last pose: its RMS over the last second 3.6–17 % of the task's peak
//! tip speed (bound 30 %; before the cylinders followed the sliding reference, issue 25,
//! it was 45–460 %, stuck where the dig had left it).

mod dig;

/// The sliding function's RMS over the last second, a fraction of the peak tip speed.
const SLIDING_END_BOUND: f64 = 0.3;

#[test]
fn every_machine_digs_under_impedance_control() {
    digs_within_bounds(dig::specs());
}

/// The zoo's machines differ from the built-in ones in every convention (axis signs, turned
/// frames, angle offsets, the base frame off the ground), none of which may change how a
/// machine digs.
#[test]
fn every_zoo_machine_digs_under_impedance_control() {
    digs_within_bounds(dig::specs_in("tests/zoo/specs", 16));
}

fn digs_within_bounds(specs: Vec<std::path::PathBuf>) {
    let mut failures = Vec::new();
    for path in specs {
        let d = match dig::dig(&path, None) {
            Ok(d) => d,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        eprintln!("{d}");
        let mut fail = |what: &str| failures.push(format!("{}: {what}\n  {d}", d.name));
        if !d.finite {
            fail("a state, reference or command was not finite");
        }
        if d.free_rms > dig::FREE_RMS_BOUND * d.reach || d.free_max > dig::FREE_MAX_BOUND * d.reach {
            fail("does not track the reference in free space");
        }
        if d.contact_at.is_none()
            || d.impedance_rms > dig::IMPEDANCE_RMS_BOUND * d.reach
            || d.impedance_max > dig::IMPEDANCE_MAX_BOUND * d.reach
        {
            fail("does not follow the target impedance after contact");
        }
        if d.payload < 0.9 * d.full_bucket || d.peak_digging_force <= 0.0 {
            fail("did not fill the bucket");
        }
        if d.sliding_end > SLIDING_END_BOUND * d.peak_speed {
            fail("the outer law's sliding function does not converge");
        }
        if d.saturated > 0.05 * d.duration || d.valve_rms.iter().any(|v| *v > dig::VALVE_RMS_BOUND) {
            fail("the valves saturate or chatter");
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
