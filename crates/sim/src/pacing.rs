//! Real-time pacing: the closed loop released against the wall clock, for software in the
//! loop with another process or a person at a controller.
//!
//! Plant step k (of length dt, s) is released at its instant, `start + k dt / speed` of wall
//! time, and is due when the next one is released. The pacer sleeps until a little before
//! the release and waits out the rest by spinning (a sleep alone wakes up to ~0.1 ms late on
//! a desktop kernel), so a paced run keeps one core busy. A step that ends after it is due
//! is a deadline miss; its lateness is by how much. The clock starts at the first step.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

/// How long before a release the pacer stops sleeping and spins.
const SPIN: Duration = Duration::from_micros(200);

/// What a paced run reports: how well it kept to the wall clock.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PacingReport {
    /// Simulated seconds per wall-clock second the run was paced to (1: real time).
    pub speed: f64,
    /// Plant steps paced.
    pub steps: u64,
    /// Steps that ended after they were due (the next step's release).
    pub deadline_misses: u64,
    /// The largest lateness of a step's end past its deadline, s (0 with no miss).
    pub worst_lateness_s: f64,
    /// The largest delay of a step's start past its release, s.
    pub worst_release_delay_s: f64,
}

/// Paces plant steps to the wall clock (see the module documentation).
#[derive(Clone, Debug)]
pub struct Pacer {
    /// Wall-clock seconds per plant step.
    period_s: f64,
    start: Option<Instant>,
    report: PacingReport,
}

impl Pacer {
    /// A pacer for plant steps of `dt_s` (s) at `speed` times real time (finite, > 0).
    pub fn new(dt_s: f64, speed: f64) -> Self {
        Self {
            period_s: dt_s / speed,
            start: None,
            report: PacingReport {
                speed,
                ..PacingReport::default()
            },
        }
    }

    /// Wait until step `k` is released (at once for the first step, which starts the clock).
    pub fn release(&mut self, k: u64) {
        let start = *self.start.get_or_insert_with(Instant::now);
        let release = start + Duration::from_secs_f64(k as f64 * self.period_s);
        let now = Instant::now();
        if let Some(wait) = release.checked_duration_since(now) {
            if wait > SPIN {
                std::thread::sleep(wait - SPIN);
            }
            while Instant::now() < release {
                std::hint::spin_loop();
            }
        }
        let delay = Instant::now()
            .saturating_duration_since(release)
            .as_secs_f64();
        let r = &mut self.report;
        r.worst_release_delay_s = r.worst_release_delay_s.max(delay);
    }

    /// Step `k` has ended: count a miss if it ended after the next release.
    pub fn ended(&mut self, k: u64) {
        let Some(start) = self.start else { return };
        let due = start + Duration::from_secs_f64((k + 1) as f64 * self.period_s);
        let late = Instant::now().saturating_duration_since(due).as_secs_f64();
        let r = &mut self.report;
        r.steps += 1;
        if late > 0.0 {
            r.deadline_misses += 1;
            r.worst_lateness_s = r.worst_lateness_s.max(late);
        }
    }

    /// The figures so far.
    pub fn report(&self) -> PacingReport {
        self.report
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paced_steps_take_their_wall_time_and_a_slow_step_is_a_miss() {
        let mut p = Pacer::new(0.001, 1.0);
        let t0 = Instant::now();
        for k in 0..50 {
            p.release(k);
            p.ended(k);
        }
        // 50 steps of 1 ms: step 49 is released at 49 ms.
        assert!(t0.elapsed() >= Duration::from_millis(49));
        assert_eq!(p.report().steps, 50);
        // A step that takes 5 ms ends about 4 ms after it is due.
        p.release(50);
        std::thread::sleep(Duration::from_millis(5));
        p.ended(50);
        let r = p.report();
        assert!(
            r.deadline_misses >= 1 && r.worst_lateness_s >= 0.0039,
            "{r:?}"
        );
        // Twice real time: 20 steps of 1 ms simulated in at least 9.5 ms.
        let mut fast = Pacer::new(0.001, 2.0);
        let t0 = Instant::now();
        for k in 0..20 {
            fast.release(k);
            fast.ended(k);
        }
        assert!(t0.elapsed() >= Duration::from_micros(9_500));
        assert_eq!(fast.report().speed, 2.0);
    }
}
