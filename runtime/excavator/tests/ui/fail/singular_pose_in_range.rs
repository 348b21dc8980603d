excavator::machine!("../../tests/corpus/invalid/singular_pose_in_range.yaml");

fn main() {}
