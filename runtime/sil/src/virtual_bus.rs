//! An in-process CAN bus: any number of endpoints, each receiving what the others send,
//! in order, on a clock the caller sets (simulated time in software-in-the-loop, the wall
//! clock in a real-time run). Fixed capacity: every queue is allocated when the bus is
//! built, and a frame that finds its receiver's queue full is counted as an overrun (as a
//! CAN controller's receive FIFO would); the bus never allocates per frame.
//!
//! Faults are injected where a real bus would corrupt frames, on the wire: a
//! [`FaultInjector`] sees every frame as it is sent and may drop, replace or delay it.
//! A [`Recorder`] attached to the bus sees what was on the wire (after the faults).

use std::cell::RefCell;
use std::rc::Rc;

use excavator_can::bus::{BusError, CanBus};
use excavator_can::frame::{Frame, Micros, Received};
use excavator_can::record::Recorder;

/// What happens to a frame on the wire.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    Deliver,
    Drop,
    /// Delivered with these bytes instead (a corrupted payload or a wrong DLC).
    Replace(Frame),
    /// Delivered this many µs later.
    Delay(Micros),
}

/// Decides the fate of each frame sent on a virtual bus.
pub trait FaultInjector {
    /// `from` is the sending endpoint's index.
    fn on_send(&mut self, now: Micros, from: usize, frame: &Frame) -> Fault;

    /// What it did, as events of the run.
    fn events(&self) -> Vec<excavator_can::record::Event> {
        Vec::new()
    }

    /// The injector itself, for a caller that knows its concrete type (a test reading a
    /// seeded plan's records).
    fn as_any(&self) -> &dyn core::any::Any;
}

/// A fixed-capacity FIFO.
#[derive(Clone, Debug)]
struct Ring<T> {
    slots: Vec<Option<T>>,
    head: usize,
    len: usize,
}

impl<T: Copy> Ring<T> {
    fn new(capacity: usize) -> Ring<T> {
        Ring { slots: vec![None; capacity.max(1)], head: 0, len: 0 }
    }

    fn push(&mut self, x: T) -> bool {
        if self.len == self.slots.len() {
            return false;
        }
        let at = (self.head + self.len) % self.slots.len();
        self.slots[at] = Some(x);
        self.len += 1;
        true
    }

    fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        let x = self.slots[self.head].take();
        self.head = (self.head + 1) % self.slots.len();
        self.len -= 1;
        x
    }

    fn peek(&self) -> Option<&T> {
        if self.len == 0 { None } else { self.slots[self.head].as_ref() }
    }
}

struct Shared {
    now: Micros,
    queues: Vec<Ring<Received>>,
    overruns: Vec<u64>,
    /// Frames held back by a delay fault: (release time, sender, frame), released in
    /// order (a frame waits behind an earlier one that is due later).
    delayed: Ring<(Micros, usize, Frame)>,
    delay_overruns: u64,
    faults: Option<Box<dyn FaultInjector>>,
    recorder: Option<Recorder>,
}

impl Shared {
    fn deliver(&mut self, from: usize, frame: Frame) {
        let r = Received { frame, time: self.now };
        if let Some(rec) = &mut self.recorder {
            rec.record(&r);
        }
        for (i, q) in self.queues.iter_mut().enumerate() {
            if i != from && !q.push(r) {
                self.overruns[i] += 1;
            }
        }
    }

    fn release_due(&mut self) {
        while let Some(&(at, from, frame)) = self.delayed.peek() {
            if at > self.now {
                break;
            }
            self.delayed.pop();
            self.deliver(from, frame);
        }
    }
}

/// The bus; [`VirtualBus::endpoint`] connects a node. Single-threaded: the nodes of a run
/// take turns on one thread.
#[derive(Clone)]
pub struct VirtualBus {
    shared: Rc<RefCell<Shared>>,
    capacity: usize,
}

impl VirtualBus {
    /// A bus whose every receive queue (and the delay line) holds `capacity` frames.
    pub fn new(capacity: usize) -> VirtualBus {
        VirtualBus {
            shared: Rc::new(RefCell::new(Shared {
                now: 0,
                queues: Vec::new(),
                overruns: Vec::new(),
                delayed: Ring::new(capacity),
                delay_overruns: 0,
                faults: None,
                recorder: None,
            })),
            capacity,
        }
    }

    /// Connects a node (before the run: this allocates its queue).
    pub fn endpoint(&self) -> Endpoint {
        let mut s = self.shared.borrow_mut();
        s.queues.push(Ring::new(self.capacity));
        s.overruns.push(0);
        Endpoint { shared: Rc::clone(&self.shared), index: s.queues.len() - 1 }
    }

    /// Moves the bus clock to `now` and delivers the delayed frames that are due.
    pub fn set_time(&self, now: Micros) {
        let mut s = self.shared.borrow_mut();
        s.now = now;
        s.release_due();
    }

    pub fn now(&self) -> Micros {
        self.shared.borrow().now
    }

    pub fn set_faults(&self, faults: Box<dyn FaultInjector>) {
        self.shared.borrow_mut().faults = Some(faults);
    }

    /// Takes the fault injector back (to read what it did).
    pub fn take_faults(&self) -> Option<Box<dyn FaultInjector>> {
        self.shared.borrow_mut().faults.take()
    }

    pub fn set_recorder(&self, recorder: Recorder) {
        self.shared.borrow_mut().recorder = Some(recorder);
    }

    pub fn take_recorder(&self) -> Option<Recorder> {
        self.shared.borrow_mut().recorder.take()
    }

    /// Frames lost because a receive queue was full, per endpoint; frames lost because the
    /// delay line was full.
    pub fn overruns(&self) -> (Vec<u64>, u64) {
        let s = self.shared.borrow();
        (s.overruns.clone(), s.delay_overruns)
    }
}

/// One node's connection to a [`VirtualBus`].
pub struct Endpoint {
    shared: Rc<RefCell<Shared>>,
    index: usize,
}

impl Endpoint {
    pub fn index(&self) -> usize {
        self.index
    }
}

impl CanBus for Endpoint {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        let mut s = self.shared.borrow_mut();
        let now = s.now;
        let fault = match &mut s.faults {
            Some(f) => f.on_send(now, self.index, frame),
            None => Fault::Deliver,
        };
        match fault {
            Fault::Deliver | Fault::Delay(0) => s.deliver(self.index, *frame),
            Fault::Drop => {}
            Fault::Replace(f) => s.deliver(self.index, f),
            Fault::Delay(d) => {
                if !s.delayed.push((now + d, self.index, *frame)) {
                    s.delay_overruns += 1;
                }
            }
        }
        Ok(())
    }

    fn recv(&mut self) -> Result<Option<Received>, BusError> {
        Ok(self.shared.borrow_mut().queues[self.index].pop())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(id: u32) -> Frame {
        Frame::new(id, false, &[id as u8]).unwrap()
    }

    #[test]
    fn every_other_endpoint_receives_in_order() {
        let bus = VirtualBus::new(4);
        let (mut a, mut b, mut c) = (bus.endpoint(), bus.endpoint(), bus.endpoint());
        bus.set_time(7);
        a.send(&frame(1)).unwrap();
        a.send(&frame(2)).unwrap();
        assert_eq!(a.recv().unwrap(), None);
        for e in [&mut b, &mut c] {
            assert_eq!(e.recv().unwrap(), Some(Received { frame: frame(1), time: 7 }));
            assert_eq!(e.recv().unwrap().map(|r| r.frame), Some(frame(2)));
            assert_eq!(e.recv().unwrap(), None);
        }
    }

    #[test]
    fn a_full_queue_counts_overruns() {
        let bus = VirtualBus::new(2);
        let (mut a, mut b) = (bus.endpoint(), bus.endpoint());
        for id in 1..=5 {
            a.send(&frame(id)).unwrap();
        }
        assert_eq!(bus.overruns().0, vec![0, 3]);
        assert_eq!(b.recv().unwrap().map(|r| r.frame), Some(frame(1)));
    }

    struct DelayAll(Micros);
    impl FaultInjector for DelayAll {
        fn on_send(&mut self, _: Micros, _: usize, _: &Frame) -> Fault {
            Fault::Delay(self.0)
        }

        fn as_any(&self) -> &dyn core::any::Any {
            self
        }
    }

    #[test]
    fn delayed_frames_arrive_when_due() {
        let bus = VirtualBus::new(4);
        let (mut a, mut b) = (bus.endpoint(), bus.endpoint());
        bus.set_faults(Box::new(DelayAll(20)));
        a.send(&frame(1)).unwrap();
        bus.set_time(19);
        assert_eq!(b.recv().unwrap(), None);
        bus.set_time(20);
        assert_eq!(b.recv().unwrap(), Some(Received { frame: frame(1), time: 20 }));
    }
}
