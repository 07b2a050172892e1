//! The memory budget: one count of the bytes that request bodies and spooled answers hold at
//! once, across all requests. A request whose bytes do not fit waits briefly for others to
//! finish, then gets 503 problem+json with `Retry-After` (counted in `/metrics`): the process
//! never holds more than the budget in them, however many clients send at once.
//!
//! Bodies under [`UNCOUNTED_BYTES`] are not counted: the concurrency limit bounds them (512
//! of 16 KiB are 8 MiB), and most requests are that small.

use std::sync::Arc;
use std::time::Duration;

use tokio::sync::{OwnedSemaphorePermit, Semaphore};

use crate::http::error::ApiError;

/// Bodies smaller than this are not counted.
pub const UNCOUNTED_BYTES: usize = 16 * 1024;

/// The budget: its bytes as a semaphore's permits.
#[derive(Debug)]
pub struct Budget {
    permits: Arc<Semaphore>,
    total: usize,
    wait: Duration,
}

/// Bytes held against the budget, given back when dropped.
#[derive(Debug)]
pub struct Held(Option<OwnedSemaphorePermit>);

impl Held {
    /// Nothing held.
    pub fn none() -> Self {
        Self(None)
    }

    /// Adds `other` to what is held.
    pub fn merge(&mut self, other: Held) {
        match (&mut self.0, other.0) {
            (Some(a), Some(b)) => a.merge(b),
            (None, b) => self.0 = b,
            (_, None) => {}
        }
    }
}

impl Budget {
    /// A budget of `total` bytes; a request waits at most `wait` for its share.
    pub fn new(total: usize, wait: Duration) -> Self {
        let total = total.clamp(1, Semaphore::MAX_PERMITS);
        Self {
            permits: Arc::new(Semaphore::new(total)),
            total,
            wait,
        }
    }

    /// Bytes held now.
    pub fn in_use(&self) -> usize {
        self.total - self.permits.available_permits()
    }

    /// Takes `bytes` of the budget, waiting at most the budget's wait for them.
    ///
    /// # Errors
    /// [`ApiError::MemoryBusy`] (503, `Retry-After`) when they do not come free in time or are
    /// more than the whole budget.
    pub async fn take(&self, bytes: usize) -> Result<Held, ApiError> {
        if bytes == 0 {
            return Ok(Held::none());
        }
        let n = u32::try_from(bytes)
            .ok()
            .filter(|_| bytes <= self.total)
            .ok_or_else(|| self.refused(bytes))?;
        if let Ok(p) = Arc::clone(&self.permits).try_acquire_many_owned(n) {
            return Ok(Held(Some(p)));
        }
        metrics::counter!("memory_budget_waits_total").increment(1);
        match tokio::time::timeout(self.wait, Arc::clone(&self.permits).acquire_many_owned(n)).await
        {
            Ok(Ok(p)) => Ok(Held(Some(p))),
            _ => Err(self.refused(bytes)),
        }
    }

    /// Takes `bytes` of the budget if they are free now, else nothing (no wait, no refusal
    /// counted): for memory that has a place to go instead (a spool's file).
    pub fn try_take(&self, bytes: usize) -> Option<Held> {
        let n = u32::try_from(bytes).ok()?;
        Arc::clone(&self.permits)
            .try_acquire_many_owned(n)
            .ok()
            .map(|p| Held(Some(p)))
    }

    fn refused(&self, bytes: usize) -> ApiError {
        metrics::counter!("memory_budget_refusals_total").increment(1);
        ApiError::MemoryBusy {
            bytes,
            budget: self.total,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn bytes_are_held_until_dropped_and_refused_past_the_budget() {
        let b = Budget::new(1000, Duration::from_millis(20));
        let a = b.take(600).await.unwrap();
        assert_eq!(b.in_use(), 600);
        // 500 more do not fit while 600 are held: refused after the wait.
        assert!(matches!(
            b.take(500).await,
            Err(ApiError::MemoryBusy {
                bytes: 500,
                budget: 1000
            })
        ));
        drop(a);
        assert_eq!(b.in_use(), 0);
        let mut c = b.take(500).await.unwrap();
        c.merge(b.take(500).await.unwrap());
        assert_eq!(b.in_use(), 1000);
        // More than the whole budget never fits.
        drop(c);
        assert!(b.take(1001).await.is_err());
        assert!(matches!(b.take(0).await, Ok(Held(None))));
        // Without waiting: what is free now, or nothing.
        let d = b.try_take(700).unwrap();
        assert!(b.try_take(400).is_none());
        drop(d);
        assert!(b.try_take(400).is_some());
    }

    #[tokio::test]
    async fn a_waiter_gets_the_bytes_given_back_within_its_wait() {
        let b = Arc::new(Budget::new(1000, Duration::from_secs(5)));
        let a = b.take(1000).await.unwrap();
        let b2 = Arc::clone(&b);
        let waiter = tokio::spawn(async move { b2.take(400).await.map(|_| ()) });
        tokio::time::sleep(Duration::from_millis(20)).await;
        drop(a);
        assert!(waiter.await.unwrap().is_ok());
    }
}
