//! Faults on the wire of the virtual bus, drawn from a seeded generator so that a faulty
//! run is as reproducible as a clean one: drop frames, delay them, silence a sender, flip
//! payload bits, change the data length. Every fault that acted is recorded (as an event
//! of the run and as a [`FaultRecord`] a test can check the watchdog's reaction against).

use excavator_sim::rng::Rng;

use crate::virtual_bus::{Fault, FaultInjector};
use excavator_can::frame::{Frame, Micros};
use excavator_can::record::{Event, Source};

/// What a rule does to a matching frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultKind {
    /// Lost with this probability.
    Drop { probability: f64 },
    /// On the wire this much later.
    Delay { by: Micros },
    /// Never on the wire.
    Silence,
    /// With this probability, one payload bit (drawn at random) is inverted.
    FlipBit { probability: f64 },
    /// The payload cut or zero-padded to this many bytes.
    Length { bytes: u8 },
}

/// A fault on the frames with these identifiers (standard or extended), sent in
/// [`from`, `until`) µs.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub ids: Vec<u32>,
    pub from: Micros,
    pub until: Micros,
    pub kind: FaultKind,
}

impl Rule {
    /// For the whole run.
    pub fn always(ids: &[u32], kind: FaultKind) -> Rule {
        Rule { ids: ids.to_vec(), from: 0, until: Micros::MAX, kind }
    }

    pub fn between(ids: &[u32], from: Micros, until: Micros, kind: FaultKind) -> Rule {
        Rule { ids: ids.to_vec(), from, until, kind }
    }
}

/// A fault that acted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FaultRecord {
    pub time: Micros,
    /// The frame as sent.
    pub frame: Frame,
    /// What reached the wire.
    pub result: Fault,
}

/// The rules, applied in order to every frame (the first that acts decides).
pub struct FaultPlan {
    rules: Vec<Rule>,
    rng: Rng,
    pub records: Vec<FaultRecord>,
    /// Every frame offered, with its time: what the sender sent, faulted or not.
    pub offered: Vec<(Micros, Frame)>,
}

impl FaultPlan {
    pub fn new(rules: Vec<Rule>, seed: u64) -> FaultPlan {
        FaultPlan { rules, rng: Rng::new(seed), records: Vec::new(), offered: Vec::new() }
    }

    fn describe(r: &FaultRecord) -> String {
        match r.result {
            Fault::Deliver => format!("{} passed", r.frame),
            Fault::Drop => format!("{} dropped", r.frame),
            Fault::Replace(f) => format!("{} corrupted to {f}", r.frame),
            Fault::Delay(d) => format!("{} delayed by {} µs", r.frame, d),
        }
    }
}

impl FaultInjector for FaultPlan {
    fn on_send(&mut self, now: Micros, _from: usize, frame: &Frame) -> Fault {
        self.offered.push((now, *frame));
        for k in 0..self.rules.len() {
            let rule = &self.rules[k];
            if now < rule.from || now >= rule.until || !rule.ids.contains(&frame.id()) {
                continue;
            }
            let fault = match rule.kind {
                FaultKind::Drop { probability } => {
                    if self.rng.uniform() < probability {
                        Fault::Drop
                    } else {
                        continue;
                    }
                }
                FaultKind::Delay { by } => Fault::Delay(by),
                FaultKind::Silence => Fault::Drop,
                FaultKind::FlipBit { probability } => {
                    let bits = 8 * frame.data().len() as u64;
                    if bits == 0 || self.rng.uniform() >= probability {
                        continue;
                    }
                    let b = self.rng.next_u64() % bits;
                    let mut data = [0u8; 8];
                    data[..frame.data().len()].copy_from_slice(frame.data());
                    data[(b / 8) as usize] ^= 1 << (b % 8);
                    match frame.with_data(&data[..frame.data().len()]) {
                        Ok(f) => Fault::Replace(f),
                        Err(_) => continue,
                    }
                }
                FaultKind::Length { bytes } => {
                    let n = usize::from(bytes.min(8));
                    let mut data = [0u8; 8];
                    let keep = n.min(frame.data().len());
                    data[..keep].copy_from_slice(&frame.data()[..keep]);
                    match frame.with_data(&data[..n]) {
                        Ok(f) => Fault::Replace(f),
                        Err(_) => continue,
                    }
                }
            };
            self.records.push(FaultRecord { time: now, frame: *frame, result: fault });
            return fault;
        }
        Fault::Deliver
    }

    fn events(&self) -> Vec<Event> {
        self.records
            .iter()
            .map(|r| Event { time: r.time, source: Source::Injector, kind: "fault", detail: FaultPlan::describe(r) })
            .collect()
    }

    fn as_any(&self) -> &dyn core::any::Any {
        self
    }
}
