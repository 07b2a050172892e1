//! Cooperative cancellation: a long run asks now and then whether anyone still waits for its
//! answer, and stops at the next step boundary if not. The token is passed in, never read
//! from the thread: a [`Scenario`](crate::dynamics::Scenario) carries its own (every run of
//! it, and every run side by side with others, looks at that one), and the platoon and the
//! queue discharge take one as an argument. [`Cancel::never`] changes nothing.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock};

/// Steps between two looks at the token: a few microseconds of work, a negligible cost.
pub const CHECK_EVERY: usize = 4096;

/// Whether the caller still waits: a shared flag that someone else may set, or none.
///
/// Tokens compare equal whatever their flags: a token does not change what a run
/// computes, only whether it finishes, so scenarios compare by their physics alone.
#[derive(Clone, Default)]
pub struct Cancel(Option<Arc<AtomicBool>>);

/// A flag that is set from the start, for [`Cancel::at_first_check`].
static SET: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(true)));

impl Cancel {
    /// A token nobody sets: the run always finishes.
    pub const fn never() -> Self {
        Self(None)
    }

    /// A token that is set when `flag` is (by whoever holds it: the HTTP layer sets it when
    /// the client has gone).
    pub fn from_flag(flag: Arc<AtomicBool>) -> Self {
        Self(Some(flag))
    }

    /// A token already set, so that a run's first look stops it: a run of fewer than
    /// [`CHECK_EVERY`] steps finishes as it would anywhere, a longer one stops at its first
    /// check (the caller then runs it again where long runs belong). The HTTP layer answers
    /// short runs on its async workers this way, without a hand-off to the blocking pool.
    pub fn at_first_check() -> Self {
        Self(Some(SET.clone()))
    }

    /// Whether the token is set.
    #[inline]
    pub fn is_cancelled(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// Whether row `k` of a run is one where it looks at the token, and the token is set.
    #[inline(always)]
    pub(crate) fn stops_at(&self, k: usize) -> bool {
        k % CHECK_EVERY == CHECK_EVERY - 1 && self.is_cancelled()
    }
}

impl std::fmt::Debug for Cancel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            None => f.write_str("Cancel::never"),
            Some(_) if self.is_cancelled() => f.write_str("Cancel(set)"),
            Some(_) => f.write_str("Cancel(unset)"),
        }
    }
}

impl PartialEq for Cancel {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_set_when_its_flag_is() {
        let flag = Arc::new(AtomicBool::new(false));
        let token = Cancel::from_flag(flag.clone());
        assert!(!token.is_cancelled());
        assert!(!token.stops_at(CHECK_EVERY - 1));
        flag.store(true, Ordering::Relaxed);
        assert!(token.is_cancelled());
        // Only at the rows where a run looks.
        assert!(!token.stops_at(CHECK_EVERY - 2));
        assert!(token.stops_at(CHECK_EVERY - 1));
        assert!(token.stops_at(2 * CHECK_EVERY - 1));
        assert!(!Cancel::never().is_cancelled());
    }

    #[test]
    fn a_token_set_at_the_start_stops_at_the_first_check() {
        assert!(Cancel::at_first_check().stops_at(CHECK_EVERY - 1));
        assert!(!Cancel::at_first_check().stops_at(0));
    }
}
