//! The DWA's velocity window and its sampling (eqs 9-10 and [`super::Dwa`], steps 1-2).

use crate::local::dwa::params::{DwaParams, Sampling};
use crate::local::robot::{RobotLimits, RobotState, VelocityWindow};

/// `V_m ∩ V_d` for `state` over `dt_s` ([`RobotLimits::reachable_window`]); with the
/// stop-at-goal switch and a braking room `g`, also `|v| <= sqrt(2 v̇_b g)` (when nothing under
/// that cap is reachable, the window's speed nearest to it: the hardest braking).
pub(super) fn window(
    limits: &RobotLimits,
    params: &DwaParams,
    state: &RobotState,
    dt_s: f64,
    braking_room_m: Option<f64>,
) -> VelocityWindow {
    let mut w = limits.reachable_window(state, dt_s);
    if let (true, Some(g)) = (params.stop_at_goal, braking_room_m) {
        let cap = (2.0 * limits.linear_decel_m_s2 * g.max(0.0)).sqrt();
        let lo = w.v_min_m_s.max(-cap);
        let hi = w.v_max_m_s.min(cap);
        if lo <= hi {
            w.v_min_m_s = lo;
            w.v_max_m_s = hi;
        } else {
            let v = if w.v_min_m_s > cap {
                w.v_min_m_s
            } else {
                w.v_max_m_s
            };
            w.v_min_m_s = v;
            w.v_max_m_s = v;
        }
    }
    w
}

/// Fills `v_out` and `w_out` with the samples of `window`'s axes ([`super::Dwa`], step 2), at
/// most `max_axis` on each.
pub(super) fn sample(
    params: &DwaParams,
    max_axis: (usize, usize),
    state: &RobotState,
    window: &VelocityWindow,
    v_out: &mut Vec<f64>,
    w_out: &mut Vec<f64>,
) {
    let (v_axis, w_axis) = axis_specs(params);
    sample_axis(
        window.v_min_m_s,
        window.v_max_m_s,
        state.v_m_s,
        v_axis,
        max_axis.0,
        v_out,
    );
    sample_axis(
        window.omega_min_rad_s,
        window.omega_max_rad_s,
        state.omega_rad_s,
        w_axis,
        max_axis.1,
        w_out,
    );
}

/// One axis of the sampling.
#[derive(Debug, Clone, Copy)]
pub(super) enum AxisSpec {
    Resolution(f64),
    Count(usize),
}

fn axis_specs(params: &DwaParams) -> (AxisSpec, AxisSpec) {
    match params.sampling {
        Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } => (
            AxisSpec::Resolution(v_res_m_s),
            AxisSpec::Resolution(omega_res_rad_s),
        ),
        Sampling::Counts {
            v_samples,
            omega_samples,
        } => (AxisSpec::Count(v_samples), AxisSpec::Count(omega_samples)),
    }
}

/// Worst-case samples per axis for any state inside the limits (buffers are sized for it),
/// including the zero [`sample_axis`] adds.
pub(super) fn max_axis_samples(limits: &RobotLimits, params: &DwaParams) -> (usize, usize) {
    let t = params.control_period_s;
    let a = limits.linear_accel_m_s2.max(limits.linear_decel_m_s2);
    let v_width = (limits.max_speed_m_s - limits.min_speed_m_s).min(2.0 * a * t);
    let w_width = (2.0 * limits.max_angular_speed_rad_s).min(2.0 * limits.angular_accel_rad_s2 * t);
    let by_res = |width: f64, res: f64| {
        let n = (width / res).floor() + 4.0;
        if n.is_finite() && n < usize::MAX as f64 {
            n as usize
        } else {
            usize::MAX
        }
    };
    match params.sampling {
        Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } => (by_res(v_width, v_res_m_s), by_res(w_width, omega_res_rad_s)),
        Sampling::Counts {
            v_samples,
            omega_samples,
        } => (v_samples.saturating_add(1), omega_samples.saturating_add(1)),
    }
}

/// Fills `out` with the samples of `[lo, hi]` ([`super::Dwa`], step 2), ascending, at most
/// `max_count` of them (the last place is kept for the zero).
pub(super) fn sample_axis(
    lo: f64,
    hi: f64,
    current: f64,
    spec: AxisSpec,
    max_count: usize,
    out: &mut Vec<f64>,
) {
    out.clear();
    if hi <= lo {
        out.push(lo);
        return;
    }
    let eps = match spec {
        AxisSpec::Count(n) => {
            if n <= 1 {
                out.push(current.clamp(lo, hi));
            } else {
                for i in 0..n {
                    let x = if i + 1 == n {
                        hi
                    } else {
                        lo + (hi - lo) * i as f64 / (n - 1) as f64
                    };
                    out.push(x);
                }
            }
            (hi - lo) / n.max(2) as f64 * 1e-6
        }
        AxisSpec::Resolution(res) => {
            // Room for the edges, the lattice and the zero; never more than the buffers were
            // sized for.
            let room = max_count.max(4) - 3;
            let res = coarsened(res, hi - lo, room);
            let eps = res * 1e-6;
            out.push(lo);
            let k0 = ((lo - current) / res).ceil();
            let k1 = ((hi - current) / res).floor();
            let (base, first, count) = if k0.is_finite() && k1.is_finite() && k1 - k0 < room as f64
            {
                (current, k0, (k1 - k0 + 1.0).max(0.0) as usize)
            } else {
                // Degenerate (the current velocity far outside the window): lattice from lo.
                (lo, 1.0, (((hi - lo) / res).floor() as usize).min(room))
            };
            for i in 0..count {
                let x = base + (first + i as f64) * res;
                let last = out.last().copied().unwrap_or(lo);
                if x - last > eps && hi - x > eps {
                    out.push(x);
                }
            }
            out.push(hi);
            eps
        }
    };
    include_zero(lo, hi, eps, out);
}

/// Adds 0 to the ascending samples `out` of `[lo, hi]` when the window contains it (merging a
/// sample within `eps` of 0 into it): with ω = 0 the robot can drive straight (an edge-to-edge
/// count over a symmetric window never contains it, and a lattice anchored on the current ω
/// skips it after a turn), and with v = 0 a robot that may reverse can stop.
fn include_zero(lo: f64, hi: f64, eps: f64, out: &mut Vec<f64>) {
    if !(lo < 0.0 && 0.0 < hi) {
        return;
    }
    let at = out.partition_point(|&x| x < 0.0);
    if out.get(at) == Some(&0.0) {
        return;
    }
    // Only interior samples merge: the window's edges stay.
    let last = out.len() - 1;
    if at < last && out[at] <= eps {
        out[at] = 0.0;
    } else if at > 1 && out[at - 1] >= -eps {
        out[at - 1] = 0.0;
    } else {
        out.insert(at, 0.0);
    }
}

/// `res`, or the smallest whole multiple of it whose lattice over a window `width` wide fits in
/// `room` points: a caller's period longer than the one the buffers were sized for widens the
/// window, and the sampling coarsens rather than exceed the planner's bound on work.
fn coarsened(res: f64, width: f64, room: usize) -> f64 {
    let need = (width / res).floor() + 1.0;
    if need.is_finite() && need > room as f64 {
        res * (need / room as f64).ceil()
    } else {
        res
    }
}
