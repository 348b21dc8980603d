excavator::machine!("../../tests/corpus/invalid/negative_mass.yaml");

fn main() {}
