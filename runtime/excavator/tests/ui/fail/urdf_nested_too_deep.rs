excavator::machine!("../../tests/corpus/invalid/urdf_nested_too_deep.yaml");

fn main() {}
