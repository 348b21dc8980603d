//! Seeds 0–3 of the machine zoo (tests/zoo/README.md), each compiled by `excavator::machine!`
//! in a module of its own, with the self-tests the macro generates. Written by
//! `cargo run -p excavator-zoo --bin write-zoo`: do not edit. One seed alone:
//! `cargo test -p excavator-zoo --test zoo_a seed_00::`.

mod seed_00 {
    excavator::machine!("specs/seed_00.yaml");
}

mod seed_01 {
    excavator::machine!("specs/seed_01.yaml");
}

mod seed_02 {
    excavator::machine!("specs/seed_02.yaml");
}

mod seed_03 {
    excavator::machine!("specs/seed_03.yaml");
}
