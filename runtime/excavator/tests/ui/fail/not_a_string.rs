excavator::machine!(pc05);

fn main() {}
