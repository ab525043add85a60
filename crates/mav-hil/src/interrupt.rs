//! Ctrl-C for a runner: the first SIGINT (or SIGTERM) sets a stop flag, so the run ends as
//! [`RunEnd::Stopped`](crate::RunEnd::Stopped) — safe positions written, log flushed, summary
//! printed; a second one ends the process at once (status 130).
//!
//! The handler only stores to the flag (async-signal-safe); it is `signal-hook`'s, the
//! ecosystem's safe wrapper around `sigaction` (this workspace forbids unsafe code). A read
//! blocked on a serial port returns `Interrupted` when the signal comes, and the runner goes
//! on to see the flag. A signal the process was started with ignored (a background job of a
//! non-interactive shell ignores SIGINT) stays ignored: SIGTERM still works then.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Sets `stop` on the first Ctrl-C (SIGINT) or SIGTERM, and exits with status 130 on the next;
/// see the [module docs](self).
///
/// # Errors
/// The operating system's, installing the handlers; on a platform other than Unix,
/// [`std::io::ErrorKind::Unsupported`].
pub fn stop_on_interrupt(stop: Arc<AtomicBool>) -> std::io::Result<()> {
    imp::install(stop)
}

#[cfg(unix)]
mod imp {
    use super::{Arc, AtomicBool};
    use signal_hook::consts::{SIGINT, SIGTERM};
    use signal_hook::flag;

    pub(super) fn install(stop: Arc<AtomicBool>) -> std::io::Result<()> {
        for sig in [SIGINT, SIGTERM] {
            // registered first, so that it sees the flag before the first signal sets it
            flag::register_conditional_shutdown(sig, 130, Arc::clone(&stop))?;
            flag::register(sig, Arc::clone(&stop))?;
        }
        Ok(())
    }
}

#[cfg(not(unix))]
mod imp {
    use super::{Arc, AtomicBool};

    pub(super) fn install(stop: Arc<AtomicBool>) -> std::io::Result<()> {
        let _ = stop;
        Err(std::io::ErrorKind::Unsupported.into())
    }
}
