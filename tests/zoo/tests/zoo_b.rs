//! Seeds 4–7 of the machine zoo (tests/zoo/README.md), each compiled by `excavator::machine!`
//! in a module of its own, with the self-tests the macro generates. Written by
//! `cargo run -p excavator-zoo --bin write-zoo`: do not edit. One seed alone:
//! `cargo test -p excavator-zoo --test zoo_b seed_04::`.

mod seed_04 {
    excavator::machine!("specs/seed_04.yaml");
}

mod seed_05 {
    excavator::machine!("specs/seed_05.yaml");
}

mod seed_06 {
    excavator::machine!("specs/seed_06.yaml");
}

mod seed_07 {
    excavator::machine!("specs/seed_07.yaml");
}
