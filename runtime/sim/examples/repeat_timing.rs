use excavator_sim::scenario::{self, Scenario};
fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(8);
    let mut t = Vec::new();
    for _ in 0..n {
        let s = std::time::Instant::now();
        let rec = scenario::simulate(&pc05::Pc05, &spec, &Scenario::default(), |_| {}).unwrap();
        t.push(s.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(rec);
    }
    let first = t[0];
    t.sort_by(f64::total_cmp);
    println!("first {:.2} ms, median {:.2} ms, min {:.2} ms", first, t[n / 2], t[0]);
}
