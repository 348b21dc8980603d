excavator::machine!("../../tests/corpus/invalid/urdf_unknown_joint.yaml");

fn main() {}
