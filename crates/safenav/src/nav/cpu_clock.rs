//! The calling thread's CPU clock, so that a control cycle's compute can be told apart from the
//! time its thread waited for a core. On a shared machine (two cores, benches running a worker
//! per core, other tenants) the wall-clock time of an occasional cycle includes a preemption of
//! several milliseconds that says nothing about the navigator; the thread's CPU time does not.
//! Both are reported ([`crate::StepInfo::compute_time`], [`crate::StepInfo::compute_cpu_time`]):
//! the wall clock is what a robot waits, the CPU time is what the navigator costs.

use std::time::Duration;

/// CPU time consumed by the calling thread so far, or `None` where the platform has no
/// per-thread clock (or the call fails). Linux counts it in nanoseconds from the scheduler's
/// accounting, not in ticks.
#[cfg(unix)]
pub(crate) fn thread_cpu_time() -> Option<Duration> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the duration of the call, and
    // CLOCK_THREAD_CPUTIME_ID needs no other argument.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 || ts.tv_sec < 0 || !(0..1_000_000_000).contains(&ts.tv_nsec) {
        return None;
    }
    Some(Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
}

/// No per-thread CPU clock off Unix.
#[cfg(not(unix))]
pub(crate) fn thread_cpu_time() -> Option<Duration> {
    None
}

/// CPU time the thread spent between two readings of [`thread_cpu_time`] (`None` if either is
/// missing or the clock went backwards).
pub(crate) fn cpu_elapsed(start: Option<Duration>, end: Option<Duration>) -> Option<Duration> {
    end?.checked_sub(start?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thread_clock_counts_work_and_not_sleep() {
        let t0 = thread_cpu_time();
        if cfg!(target_os = "linux") {
            assert!(t0.is_some(), "Linux has a thread CPU clock");
        }
        let Some(t0) = t0 else {
            return; // a platform without one
        };
        std::thread::sleep(Duration::from_millis(30));
        let slept = cpu_elapsed(Some(t0), thread_cpu_time()).unwrap();
        // Sleeping costs (almost) no CPU time.
        assert!(
            slept < Duration::from_millis(15),
            "{slept:?} while sleeping"
        );
        let t1 = thread_cpu_time();
        let mut x = 0u64;
        let wall = std::time::Instant::now();
        while wall.elapsed() < Duration::from_millis(20) {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let worked = cpu_elapsed(t1, thread_cpu_time()).unwrap();
        assert!(worked > Duration::ZERO && worked <= wall.elapsed() + Duration::from_millis(1));
        assert_eq!(cpu_elapsed(None, t1), None);
        assert_eq!(cpu_elapsed(thread_cpu_time(), t1), None, "backwards");
    }
}
