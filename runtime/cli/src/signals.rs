//! The signals that ask a run on the bus to stop: SIGINT (Ctrl-C), SIGTERM (`kill`,
//! systemd, docker) and SIGHUP (a closed terminal) are one request, obeyed the same way —
//! the PC clears the axis enable, the virtual machine holds its valves at zero, the loop
//! ends a few samples later, and every log is flushed in whole lines and put in place.
//! The handlers only store which signal came (signal-hook's async-signal-safe flags); the
//! loops read it each sample.

use excavator_can::stop::{Signal, StopFlag};

use crate::Failure;

/// The signal numbers of [`Signal`].
fn number(s: Signal) -> i32 {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    match s {
        Signal::Interrupt => SIGINT,
        Signal::Terminate => SIGTERM,
        Signal::HangUp => SIGHUP,
    }
}

/// Installs the handlers (before any file of the run is created, so that a signal never
/// finds it half written); the flag they raise.
pub fn stop_on_signals() -> Result<StopFlag, Failure> {
    let flag = StopFlag::default();
    for s in Signal::ALL {
        signal_hook::flag::register_usize(number(s), flag.cell(), s.code())
            .map_err(|e| Failure::Internal(format!("cannot install the {} handler: {e}", s.name())))?;
    }
    Ok(flag)
}
