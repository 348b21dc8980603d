excavator::machine!("../../tests/corpus/invalid/cylinder_too_short.yaml");

fn main() {}
