//! Login attempts per user name and client address: at most [`ATTEMPTS`]
//! in [`WINDOW`]; past that the login answers 429 until the oldest attempt
//! leaves the window. Kept in memory (a restart forgets, which is fine for
//! slowing guessing down).

use std::collections::{HashMap, VecDeque};
use std::net::IpAddr;
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub const ATTEMPTS: usize = 10;
pub const WINDOW: Duration = Duration::from_secs(600);

/// A user name (lower case) and the address the attempts came from.
type Key = (String, Option<IpAddr>);

#[derive(Debug, Default)]
pub struct LoginThrottle {
    seen: Mutex<HashMap<Key, VecDeque<Instant>>>,
}

impl LoginThrottle {
    /// Records an attempt; `Err(wait)` when there were too many already.
    pub fn attempt(&self, username: &str, from: Option<IpAddr>) -> Result<(), Duration> {
        let now = Instant::now();
        let mut seen = self.seen.lock().expect("not poisoned");
        // Forget keys whose attempts have all left the window.
        if seen.len() > 10_000 {
            seen.retain(|_, times| times.back().is_some_and(|t| now - *t < WINDOW));
        }
        let times = seen.entry((username.to_lowercase(), from)).or_default();
        while times.front().is_some_and(|t| now - *t >= WINDOW) {
            times.pop_front();
        }
        if times.len() >= ATTEMPTS {
            let oldest = *times.front().expect("not empty");
            return Err(WINDOW.saturating_sub(now - oldest));
        }
        times.push_back(now);
        Ok(())
    }

    /// A successful login clears the user's attempts from that address.
    pub fn succeeded(&self, username: &str, from: Option<IpAddr>) {
        self.seen
            .lock()
            .expect("not poisoned")
            .remove(&(username.to_lowercase(), from));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn too_many_attempts_wait() {
        let t = LoginThrottle::default();
        let here: Option<IpAddr> = "127.0.0.1".parse().ok();
        for _ in 0..ATTEMPTS {
            assert!(t.attempt("Ana", here).is_ok());
        }
        let wait = t.attempt("ana", here).unwrap_err();
        assert!(wait > Duration::from_secs(590), "{wait:?}");
        assert!(
            t.attempt("ana", "10.0.0.1".parse().ok()).is_ok(),
            "per address"
        );
        assert!(t.attempt("ben", here).is_ok(), "per user");
        t.succeeded("ana", here);
        assert!(t.attempt("ana", here).is_ok());
    }
}
