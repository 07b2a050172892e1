//! Cooperative cancellation: a long run asks now and then whether anyone still waits for its
//! answer, and stops at the next step boundary if not. The caller sets the flag for the
//! current thread with [`with_flag`] (the HTTP layer does when the client has gone); with no
//! flag set, nothing changes and no run is ever cancelled.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Steps between two looks at the flag: a few microseconds of work, a negligible cost.
pub const CHECK_EVERY: usize = 4096;

thread_local! {
    static FLAG: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Runs `f` with `flag` as this thread's cancellation flag (restored afterwards).
pub fn with_flag<R>(flag: Arc<AtomicBool>, f: impl FnOnce() -> R) -> R {
    let previous = FLAG.with(|c| c.replace(Some(flag)));
    struct Restore(Option<Arc<AtomicBool>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            FLAG.with(|c| *c.borrow_mut() = previous);
        }
    }
    let _restore = Restore(previous);
    f()
}

/// Runs `f` so that its first look at the flag stops it: a run of fewer than
/// [`CHECK_EVERY`] steps finishes as it would anywhere, a longer one stops at its first check
/// (the caller then runs it again where long runs belong). The HTTP layer answers short runs
/// on its async workers this way, without a hand-off to the blocking pool.
pub fn short_only<R>(f: impl FnOnce() -> R) -> R {
    static STOP_AT_FIRST_CHECK: std::sync::LazyLock<Arc<AtomicBool>> =
        std::sync::LazyLock::new(|| Arc::new(AtomicBool::new(true)));
    with_flag(STOP_AT_FIRST_CHECK.clone(), f)
}

/// Whether this thread's flag is set.
pub fn is_cancelled() -> bool {
    FLAG.with(|c| {
        c.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flag_is_scoped_to_the_call() {
        assert!(!is_cancelled());
        let flag = Arc::new(AtomicBool::new(false));
        with_flag(flag.clone(), || {
            assert!(!is_cancelled());
            flag.store(true, Ordering::Relaxed);
            assert!(is_cancelled());
        });
        assert!(!is_cancelled(), "restored after the call");
    }

    #[test]
    fn a_short_only_call_stops_at_its_first_check() {
        assert!(short_only(is_cancelled));
        assert!(!is_cancelled(), "restored after the call");
    }
}
