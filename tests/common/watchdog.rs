//! Runs a piece of work on its own thread with a deadline, so that a property or fuzz case
//! that would hang or panic is reported as such instead of stalling or aborting the suite.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc;
use std::time::Duration;

/// What became of the work.
#[derive(Debug)]
pub enum Ran<T> {
    /// It returned.
    Done(T),
    /// It panicked, with this message.
    Panicked(String),
    /// It did not finish within the deadline (the thread is left behind).
    Hung,
}

/// Runs `work` with a deadline of `limit`. Panics are caught (their message kept) and the
/// default panic hook is left in place, so the panic is also printed where it happened.
pub fn run<T: Send + 'static>(
    limit: Duration,
    work: impl FnOnce() -> T + Send + 'static,
) -> Ran<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = catch_unwind(AssertUnwindSafe(work));
        let _ = tx.send(r);
    });
    match rx.recv_timeout(limit) {
        Ok(Ok(v)) => Ran::Done(v),
        Ok(Err(payload)) => Ran::Panicked(
            payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into()),
        ),
        Err(mpsc::RecvTimeoutError::Timeout) => Ran::Hung,
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            Ran::Panicked("the worker ended without an answer".into())
        }
    }
}
