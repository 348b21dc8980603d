excavator::machine!("../../tests/corpus/invalid/unknown_field.yaml");

fn main() {}
