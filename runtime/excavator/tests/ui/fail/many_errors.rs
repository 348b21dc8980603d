excavator::machine!("../../tests/corpus/invalid/many_errors.yaml");

fn main() {}
