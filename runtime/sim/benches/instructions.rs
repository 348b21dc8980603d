//! Instructions per 1 ms axis sample of the default run under callgrind (needs valgrind):
//! `cargo bench -p excavator-sim --bench instructions`. The figure is the difference of
//! two runs of the default scenario, 12 s and 2 s long, over the 10 000 samples between
//! them, so that start-up, preparation and the first seconds cancel out; unlike the
//! wall-clock benchmark it is the same on every run (docs/performance.md).

use excavator_sim::scenario::{self, Scenario};

fn child(duration: f64) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let s = Scenario { duration: Some(duration), ..Scenario::default() };
    let rec = scenario::simulate(&pc05::Pc05, &spec, &s, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    std::hint::black_box(rec.samples.len());
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        child(args.get(i + 1).and_then(|d| d.parse().ok()).unwrap_or(0.0));
        return;
    }
    let (long, short) = (12.0, 2.0);
    let count = |d: f64| excavator_tests::callgrind::instructions_by_thread_of_self(&["--child", &d.to_string()]);
    match (count(long), count(short)) {
        (Ok(a), Ok(b)) => {
            let samples = (long - short) / 1e-3;
            let per_sample = |i: usize| {
                let (a, b) = (a.get(i).copied().unwrap_or(0), b.get(i).copied().unwrap_or(0));
                a.saturating_sub(b) as f64 / samples
            };
            println!("default run (PC05 dig): {:.0} instructions per 1 ms sample", per_sample(0));
            // The run is single-threaded; a thread it started would be counted apart.
            for i in 1..a.len().max(b.len()) {
                println!("                        {:.0} in its thread {}", per_sample(i), i + 1);
            }
        }
        (Err(e), _) | (_, Err(e)) => println!("{e}"),
    }
}
