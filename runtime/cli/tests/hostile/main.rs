//! The hostile-input suite: the `excavator` binary run on inputs built to break it, each
//! under a wall-clock timeout and a memory limit, in a temporary directory of its own.
//!
//! Every case asserts its exit code, that nothing panicked or was killed, that its message
//! says what is wrong (and where, when there is a file), and that the run left exactly the
//! files it may leave in its directory. One module per class of issue 18; each class is one
//! test that runs all its cases and reports every failure at once.

// Each class uses the builders and checks it needs, not all of them.
#[allow(dead_code)]
mod harness;

mod eval;
mod logs;
mod names;
mod numbers;
mod outputs;
mod pc05_edits;
mod readers;
mod signals;
mod summaries;

/// The suite's size is part of its promise (issue 18: at least 150 cases across the
/// subcommands), so that a class cannot quietly shrink to a token case or two.
#[test]
fn the_suite_has_at_least_150_cases() {
    let per_class = [
        ("readers", readers::cases().len()),
        ("logs", logs::cases().len()),
        ("eval", eval::cases().len()),
        ("summaries", summaries::cases().len()),
        ("numbers", numbers::cases().len()),
        ("names", names::cases().len()),
        ("outputs", outputs::cases().len()),
        ("signals", signals::cases().len()),
    ];
    let total: usize = per_class.iter().map(|(_, n)| n).sum();
    assert!(total >= 150, "the hostile-input suite has {total} cases: {per_class:?}");
    for (class, n) in per_class {
        assert!(n >= 5, "the {class} class has only {n} cases");
    }
}
