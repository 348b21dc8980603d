//! Seeds 12–15 of the machine zoo (tests/zoo/README.md), each compiled by `excavator::machine!`
//! in a module of its own, with the self-tests the macro generates. Written by
//! `cargo run -p excavator-zoo --bin write-zoo`: do not edit. One seed alone:
//! `cargo test -p excavator-zoo --test zoo_d seed_12::`.

mod seed_12 {
    excavator::machine!("specs/seed_12.yaml");
}

mod seed_13 {
    excavator::machine!("specs/seed_13.yaml");
}

mod seed_14 {
    excavator::machine!("specs/seed_14.yaml");
}

mod seed_15 {
    excavator::machine!("specs/seed_15.yaml");
}
