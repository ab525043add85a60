//! Ctrl-C for a runner: the first SIGINT (or SIGTERM) sets a stop flag, so the run ends as
//! [`RunEnd::Stopped`](crate::RunEnd::Stopped) — safe positions written, log flushed, summary
//! printed; a second one ends the process at once (status 130).
//!
//! Safe code only: the two signals are blocked in the calling thread (and so in every thread
//! it starts afterwards) and a dedicated thread takes them with `sigwait`. Call
//! [`stop_on_interrupt`] first thing in `main`, before any other thread is started: a thread
//! started earlier keeps the default action, and a Ctrl-C delivered to it ends the process.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Sets `stop` on the first Ctrl-C (SIGINT) or SIGTERM; see the [module docs](self).
///
/// # Errors
/// The operating system's, blocking the signals or starting the thread; on a platform other
/// than Unix, [`std::io::ErrorKind::Unsupported`].
pub fn stop_on_interrupt(stop: Arc<AtomicBool>) -> std::io::Result<()> {
    imp::install(stop)
}

#[cfg(unix)]
mod imp {
    use super::{Arc, AtomicBool, Ordering};
    use nix::sys::signal::{SigSet, Signal};

    pub(super) fn install(stop: Arc<AtomicBool>) -> std::io::Result<()> {
        let mut set = SigSet::empty();
        set.add(Signal::SIGINT);
        set.add(Signal::SIGTERM);
        set.thread_block().map_err(std::io::Error::from)?;
        std::thread::Builder::new()
            .name("interrupt".into())
            .spawn(move || {
                if set.wait().is_ok() {
                    stop.store(true, Ordering::SeqCst);
                }
                if set.wait().is_ok() {
                    std::process::exit(130);
                }
            })?;
        Ok(())
    }
}

#[cfg(not(unix))]
mod imp {
    use super::{Arc, AtomicBool, Ordering};

    pub(super) fn install(stop: Arc<AtomicBool>) -> std::io::Result<()> {
        let _ = (stop, Ordering::SeqCst);
        Err(std::io::ErrorKind::Unsupported.into())
    }
}
