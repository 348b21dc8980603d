//! Nothing this crate exports allocates — the generated functions (on good input and on the
//! error paths), the CAN codec and the controllers — under a counting global allocator; the
//! tests are `excavator_tests::generated_allocation_tests!`, the same for every machine.

excavator_tests::generated_allocation_tests! { mini, Mini }
