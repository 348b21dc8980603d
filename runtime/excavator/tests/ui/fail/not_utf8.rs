excavator::machine!("../../tests/corpus/invalid/not_utf8.yaml");

fn main() {}
