excavator::machine!("../../tests/corpus/invalid/dead_point.yaml");

fn main() {}
