//! The real-time loops: against the wall clock, sleeping until each sample's deadline,
//! with every sample's lateness (jitter) and compute time measured and deadline misses
//! counted — measured and reported, never assumed.
//!
//! - [`run_pc`]: the PC alone on a bus (SocketCAN), one controller sample per period.
//!
//! The virtual machine's loops (alone, or beside the PC on the in-process bus) are
//! `excavator-sil`'s, on the same [`Timing`] and [`wait_until`].

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use excavator_control::{Machine, TipReference};

use crate::bus::{BusError, CanBus};
use crate::codec::Codec;
use crate::frame::{Frame, Micros, Received};
use crate::pc::PcNode;
use crate::record::Recorder;

/// A histogram of durations in 10 µs bins up to 100 ms (and one bin beyond): fixed size, so
/// recording allocates nothing.
#[derive(Clone, Debug)]
pub struct Histogram {
    bins: Box<[u64; 10_001]>,
    pub count: u64,
    pub sum_us: f64,
    pub max_us: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram { bins: Box::new([0; 10_001]), count: 0, sum_us: 0.0, max_us: 0.0 }
    }
}

impl Histogram {
    pub fn record(&mut self, d: Duration) {
        let us = d.as_secs_f64() * 1e6;
        self.bins[((us / 10.0) as usize).min(10_000)] += 1;
        self.count += 1;
        self.sum_us += us;
        self.max_us = self.max_us.max(us);
    }

    pub fn mean_us(&self) -> f64 {
        if self.count == 0 { 0.0 } else { self.sum_us / self.count as f64 }
    }

    /// The duration below which a fraction `q` of the samples lie, µs (to the bin).
    pub fn quantile_us(&self, q: f64) -> f64 {
        let target = (q * self.count as f64).ceil() as u64;
        let mut seen = 0;
        for (i, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= target.max(1) {
                return ((i as f64 + 1.0) * 10.0).min(self.max_us);
            }
        }
        self.max_us
    }
}

/// What a real-time loop measured.
#[derive(Clone, Debug, Default)]
pub struct Timing {
    /// The period, µs.
    pub period_us: u64,
    pub samples: u64,
    /// Samples that finished after their period had ended.
    pub misses: u64,
    /// How late each sample started after its deadline (the wake-up jitter).
    pub lateness: Histogram,
    /// How long each sample took.
    pub compute: Histogram,
}

impl Timing {
    pub fn report(&self, what: &str) -> String {
        format!(
            "{what}: {} samples of {} µs, {} deadline misses; start jitter mean {:.0} µs, p99 {:.0} µs, max {:.0} µs; compute mean {:.0} µs, p99 {:.0} µs, max {:.0} µs",
            self.samples,
            self.period_us,
            self.misses,
            self.lateness.mean_us(),
            self.lateness.quantile_us(0.99),
            self.lateness.max_us,
            self.compute.mean_us(),
            self.compute.quantile_us(0.99),
            self.compute.max_us,
        )
    }
}

/// Sleeps until `deadline`; how late it woke.
pub fn wait_until(deadline: Instant) -> Duration {
    let now = Instant::now();
    if deadline > now {
        std::thread::sleep(deadline - now);
    }
    Instant::now().saturating_duration_since(deadline)
}

/// Now, µs since the Unix epoch.
pub fn epoch_us() -> Micros {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_micros() as u64)
}

/// A bus whose every frame, sent or received, goes to a recorder (the candump log of a
/// node on a real bus).
pub struct Recorded<B> {
    pub bus: B,
    pub recorder: Recorder,
}

impl<B: CanBus> CanBus for Recorded<B> {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        self.bus.send(frame)?;
        self.recorder.record(&Received { frame: *frame, time: epoch_us() });
        Ok(())
    }

    fn recv(&mut self) -> Result<Option<Received>, BusError> {
        let r = self.bus.recv()?;
        if let Some(r) = &r {
            self.recorder.record(r);
        }
        Ok(r)
    }
}

/// How a real-time loop ended.
#[derive(Clone, Debug, PartialEq)]
pub enum End {
    /// The run's duration was reached.
    Done,
    /// Stopped: a signal, or the safe state (after it was held for a few samples).
    Stopped(String),
    /// A node on this side of the bus could not go on (a simulated plant that diverged).
    Failed(String),
}

/// Samples the PC keeps sending the safe state after a trip before the loop ends.
pub const SAFE_STATE_SAMPLES: u64 = 10;

/// The PC alone: every controller sample period a sample at the wall clock's time;
/// `reference` gives the tip reference at a time since the start, s. A signal (SIGINT,
/// SIGTERM, SIGHUP) reaches it through its [`PcConfig::interrupt`](crate::pc::PcConfig)
/// and ends the loop once the safe state has been sent for [`SAFE_STATE_SAMPLES`].
pub fn run_pc<M: Machine, C: Codec, B: CanBus>(
    pc: &mut PcNode<M, C>,
    bus: &mut B,
    reference: &dyn Fn(f64) -> TipReference,
    duration: f64,
) -> (Timing, End) {
    let period = Duration::from_secs_f64(pc.sample_time());
    let mut timing = Timing { period_us: period.as_micros() as u64, ..Timing::default() };
    let start = Instant::now();
    let n = (duration / pc.sample_time()).round() as u64;
    let mut safe_for = 0;
    for k in 0..n {
        let deadline = start + period * k as u32;
        timing.lateness.record(wait_until(deadline));
        let began = Instant::now();
        pc.step(epoch_us(), &reference(k as f64 * pc.sample_time()), bus);
        let took = began.elapsed();
        timing.compute.record(took);
        timing.samples += 1;
        if Instant::now() > deadline + period {
            timing.misses += 1;
        }
        if pc.trip().is_some() {
            safe_for += 1;
            if safe_for > SAFE_STATE_SAMPLES {
                let cause = pc.trip().map(|t| t.cause.to_string()).unwrap_or_default();
                return (timing, End::Stopped(cause));
            }
        }
    }
    (timing, End::Done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_come_from_the_bins() {
        let mut h = Histogram::default();
        for us in [5u64, 15, 25, 35, 1000] {
            h.record(Duration::from_micros(us));
        }
        assert_eq!(h.count, 5);
        assert_eq!(h.quantile_us(0.5), 30.0);
        assert_eq!(h.quantile_us(1.0), 1000.0);
        assert_eq!(h.max_us, 1000.0);
        assert!((h.mean_us() - 216.0).abs() < 1e-9);
    }
}
