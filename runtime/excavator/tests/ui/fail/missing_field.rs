excavator::machine!("../../tests/corpus/invalid/missing_field.yaml");

fn main() {}
