excavator::machine!("../../tests/corpus/invalid/wrong_dimension.yaml");

fn main() {}
