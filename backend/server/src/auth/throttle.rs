//! Login attempts: at most [`ATTEMPTS`] per user name and client address in
//! [`WINDOW`] (IPv6 addresses counted by their /64, which one client may
//! rotate through), and at most [`ATTEMPTS_PER_USER`] per user name from
//! anywhere; past that the login answers 429 until the oldest attempt
//! leaves the window. At most [`MAX_TRACKED`] keys are kept (a flood of new
//! names gets 429 too). Kept in memory: a restart forgets, which is fine for
//! slowing guessing down.

use std::collections::{HashMap, VecDeque};
use std::net::IpAddr;
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub const ATTEMPTS: usize = 10;
pub const ATTEMPTS_PER_USER: usize = 100;
pub const WINDOW: Duration = Duration::from_secs(600);
pub const MAX_TRACKED: usize = 100_000;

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
        let name = username.to_lowercase();
        let keys = [(name.clone(), from.map(bucket)), (name, None)];
        if keys.iter().any(|k| !seen.contains_key(k)) && seen.len() >= MAX_TRACKED {
            // Forget keys whose attempts have all left the window.
            seen.retain(|_, times| times.back().is_some_and(|t| now - *t < WINDOW));
            if seen.len() >= MAX_TRACKED {
                return Err(Duration::from_secs(60));
            }
        }
        for (key, limit) in keys.iter().zip([ATTEMPTS, ATTEMPTS_PER_USER]) {
            let times = seen.entry(key.clone()).or_default();
            while times.front().is_some_and(|t| now - *t >= WINDOW) {
                times.pop_front();
            }
            if times.len() >= limit {
                let oldest = *times.front().expect("not empty");
                return Err(WINDOW.saturating_sub(now - oldest));
            }
        }
        for key in keys {
            seen.entry(key).or_default().push_back(now);
        }
        Ok(())
    }

    /// A successful login clears the user's attempts from that address.
    pub fn succeeded(&self, username: &str, from: Option<IpAddr>) {
        self.seen
            .lock()
            .expect("not poisoned")
            .remove(&(username.to_lowercase(), from.map(bucket)));
    }
}

/// The address a client is counted by: itself for IPv4, its /64 for IPv6.
fn bucket(ip: IpAddr) -> IpAddr {
    match ip {
        IpAddr::V4(_) => ip,
        IpAddr::V6(v6) => {
            let s = v6.segments();
            IpAddr::V6(std::net::Ipv6Addr::new(s[0], s[1], s[2], s[3], 0, 0, 0, 0))
        }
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
        // One IPv6 client rotating through its /64 is one client.
        let t = LoginThrottle::default();
        for i in 0..ATTEMPTS as u16 {
            let ip = IpAddr::V6(std::net::Ipv6Addr::new(0xfd00, 0, 0, 1, 0, 0, 0, i + 1));
            assert!(t.attempt("cy", Some(ip)).is_ok());
        }
        let next = IpAddr::V6(std::net::Ipv6Addr::new(0xfd00, 0, 0, 1, 9, 9, 9, 9));
        assert!(t.attempt("cy", Some(next)).is_err());
        // And from everywhere at once, a name gets ATTEMPTS_PER_USER.
        let t = LoginThrottle::default();
        for i in 0..ATTEMPTS_PER_USER as u32 {
            let ip = IpAddr::V4(std::net::Ipv4Addr::from(0x0a00_0000 + i * 256));
            assert!(t.attempt("dee", Some(ip)).is_ok());
        }
        let elsewhere = IpAddr::V4(std::net::Ipv4Addr::from(0x0b00_0000u32));
        assert!(t.attempt("dee", Some(elsewhere)).is_err());
    }
}
