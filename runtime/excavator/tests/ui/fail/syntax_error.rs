excavator::machine!("../../tests/corpus/invalid/syntax_error.yaml");

fn main() {}
