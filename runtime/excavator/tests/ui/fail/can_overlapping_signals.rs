excavator::machine!("../../tests/corpus/invalid/can_overlapping_signals.yaml");

fn main() {}
