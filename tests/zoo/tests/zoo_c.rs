//! Seeds 8–11 of the machine zoo (tests/zoo/README.md), each compiled by `excavator::machine!`
//! in a module of its own, with the self-tests the macro generates. Written by
//! `cargo run -p excavator-zoo --bin write-zoo`: do not edit. One seed alone:
//! `cargo test -p excavator-zoo --test zoo_c seed_08::`.

mod seed_08 {
    excavator::machine!("specs/seed_08.yaml");
}

mod seed_09 {
    excavator::machine!("specs/seed_09.yaml");
}

mod seed_10 {
    excavator::machine!("specs/seed_10.yaml");
}

mod seed_11 {
    excavator::machine!("specs/seed_11.yaml");
}
