excavator::machine!("tests/ui/specs/no_such_spec.yaml");

fn main() {}
