//! A control step allocates nothing: a counting global allocator, per thread.

#![allow(unsafe_code)]

mod plants;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use excavator_control::{Cascade, Machine, Sensors, TipReference};
use nalgebra::Vector3;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded to the system allocator unchanged; counting touches only
// a const-initialised thread-local (no allocation, no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = std::hint::black_box(f());
    (ALLOCATIONS.with(Cell::get) - before, r)
}

#[test]
fn the_counter_sees_a_heap_allocation() {
    let (n, v) = allocations(|| vec![0u8; 32]);
    assert!(n >= 1 && v.len() == 32);
}

#[test]
fn a_control_step_does_not_allocate() {
    let (m, _, gains) = plants::pc05();
    let q = Vector3::new(0.4, -1.3, -0.9);
    let sensors = Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [15e3, -2e3, 1e3],
        head_pressures: [6e6, 3e6, 4e6],
        rod_pressures: [4e6, 4e6, 2e6],
    };
    let reference = TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0));
    let mut impedance = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
    let mut position = Cascade::position(&m, &gains);
    let mut hybrid = Cascade::hybrid(&m, &gains);
    let (n, sum) = allocations(|| {
        let mut sum = 0.0;
        for _ in 0..100 {
            sum += impedance.step(&m, &reference, &sensors).valve_voltages[0];
            sum += position.step(&m, &reference, &sensors).valve_voltages[1];
            sum += hybrid.step(&m, &reference, &sensors).valve_voltages[2];
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "300 control steps allocated {n} times");
}
