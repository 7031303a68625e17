//! SIGINT, SIGTERM and SIGHUP for a long run: the first sets the sweep's cancellation flag (the
//! engine stops at the next block, removes its temporary files and says what is complete) and
//! records which signal it was, for the exit status `128 + signal` (130, 143, 129); a second
//! one ends the process at once with that status, for a user who will not wait for a slow
//! block (the next run in that directory removes what it left).
//!
//! The long commands install these: `hevis sweep`, `sensitivity`, `tolerance` (which stop at
//! the next block of their evaluations, nothing written) and `optimize` (which stops between
//! generations, writing its `--checkpoint` first so that `--resume` continues). The short
//! commands keep the default dispositions, so a signal ends them as usual; the files they
//! write are small and written whole by a rename.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The signals a sweep stops on.
pub const STOPPING: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// The installed handlers' state.
pub struct Signals {
    cancel: Arc<AtomicBool>,
    received: Arc<AtomicUsize>,
}

impl Signals {
    /// Installs the handlers.
    pub fn install() -> std::io::Result<Signals> {
        let cancel = Arc::new(AtomicBool::new(false));
        let received = Arc::new(AtomicUsize::new(0));
        for signal in STOPPING {
            // In this order: a second signal finds the flag set and exits; the first sets it.
            signal_hook::flag::register_conditional_shutdown(
                signal,
                128 + signal,
                Arc::clone(&cancel),
            )?;
            signal_hook::flag::register_usize(signal, Arc::clone(&received), signal as usize)?;
            signal_hook::flag::register(signal, Arc::clone(&cancel))?;
        }
        Ok(Signals { cancel, received })
    }

    /// The flag the sweep engine reads.
    pub fn flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.cancel)
    }

    /// The signal received, if any.
    pub fn received(&self) -> Option<i32> {
        match self.received.load(Ordering::SeqCst) {
            0 => None,
            n => Some(n as i32),
        }
    }
}

/// `SIGINT` for 2, and so on.
pub fn name(signal: i32) -> String {
    match signal {
        SIGINT => "SIGINT".to_string(),
        SIGTERM => "SIGTERM".to_string(),
        SIGHUP => "SIGHUP".to_string(),
        other => format!("signal {other}"),
    }
}
