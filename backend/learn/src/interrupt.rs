//! Stopping long work from inside its loops.
//!
//! A learner's inner loops (induction steps, EM iterations, annealing
//! sweeps, coordinate descent) ask an [`Interrupt`] whether to stop. The
//! caller decides what "stop" means (a cancel button, a time or memory
//! budget); the learner only stops early and returns the best it has, so
//! its result stays well-formed. Whether that result is used is the
//! caller's business: a job runner that interrupted the work reports it
//! cancelled or over budget instead of storing it.
//!
//! The default never stops, so configs built with `..Default::default()`
//! and plain library calls behave as before.

use std::fmt;
use std::sync::Arc;

/// A question a loop asks now and then: should I stop?
#[derive(Clone, Default)]
pub struct Interrupt {
    check: Option<Arc<dyn Fn() -> bool + Send + Sync>>,
}

impl Interrupt {
    /// Never stops.
    pub fn never() -> Interrupt {
        Interrupt::default()
    }

    /// Stops once `check` returns true (it is called often: keep it cheap).
    pub fn new(check: impl Fn() -> bool + Send + Sync + 'static) -> Interrupt {
        Interrupt {
            check: Some(Arc::new(check)),
        }
    }

    /// Whether the work should stop now.
    pub fn stop(&self) -> bool {
        self.check.as_ref().is_some_and(|c| c())
    }
}

impl fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self.check {
            Some(_) => "Interrupt(set)",
            None => "Interrupt(never)",
        })
    }
}

/// Two configs that differ only in how they are interrupted are the same
/// settings.
impl PartialEq for Interrupt {
    fn eq(&self, _: &Interrupt) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn stops_when_its_check_says_so() {
        assert!(!Interrupt::never().stop());
        let flag = Arc::new(AtomicBool::new(false));
        let f = flag.clone();
        let i = Interrupt::new(move || f.load(Ordering::Relaxed));
        assert!(!i.stop());
        flag.store(true, Ordering::Relaxed);
        assert!(i.stop());
        assert!(i.clone().stop());
    }
}
