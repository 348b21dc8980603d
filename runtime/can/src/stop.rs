//! A request from outside the control loop to stop: a signal (SIGINT from Ctrl-C, SIGTERM
//! from `kill`, systemd or docker, SIGHUP from a closed terminal), raised by the handler and
//! obeyed by the loops and the PC's watchdog, which ends the run through the safe state.
//! The handler itself lives with the command line; this crate only reads the flag.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Which signal asked the run to stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    Interrupt,
    Terminate,
    HangUp,
}

impl Signal {
    pub const ALL: [Signal; 3] = [Signal::Interrupt, Signal::Terminate, Signal::HangUp];

    pub fn name(self) -> &'static str {
        match self {
            Signal::Interrupt => "SIGINT",
            Signal::Terminate => "SIGTERM",
            Signal::HangUp => "SIGHUP",
        }
    }

    /// The flag's value for this signal (0 is "no request").
    pub fn code(self) -> usize {
        match self {
            Signal::Interrupt => 1,
            Signal::Terminate => 2,
            Signal::HangUp => 3,
        }
    }

    fn from_code(code: usize) -> Option<Signal> {
        Signal::ALL.into_iter().find(|s| s.code() == code)
    }
}

/// The shared flag: cloned into the signal handler and every loop that must obey it.
#[derive(Clone, Debug, Default)]
pub struct StopFlag(Arc<AtomicUsize>);

impl StopFlag {
    pub fn raise(&self, signal: Signal) {
        self.0.store(signal.code(), Ordering::Relaxed);
    }

    /// The signal that asked to stop, if one did.
    pub fn raised(&self) -> Option<Signal> {
        Signal::from_code(self.0.load(Ordering::Relaxed))
    }

    /// The cell a signal handler stores [`Signal::code`] into (signal-hook's
    /// `flag::register_usize`), without this crate linking the handler.
    pub fn cell(&self) -> Arc<AtomicUsize> {
        Arc::clone(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_each_signal_is_told_apart_through_the_cell() {
        for s in Signal::ALL {
            let flag = StopFlag::default();
            assert_eq!(flag.raised(), None);
            flag.cell().store(s.code(), Ordering::Relaxed);
            assert_eq!(flag.raised(), Some(s));
            assert!(s.name().starts_with("SIG"));
        }
    }
}
