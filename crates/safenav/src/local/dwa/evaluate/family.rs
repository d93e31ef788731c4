//! Bounds shared by the samples of one ω: the cycle's linear velocities `v_lo..=v_hi` with that
//! ω put pose k at `start + v dt U_k`, all on one short segment of length
//! `(v_hi - v_lo) dt |U_k|` (the unit path `U_k` depends on ω alone). A lower bound of the static
//! clearance at that segment's midpoint, less half its length, bounds the clearance at pose k of
//! every sample of the family; so does the distance to a moving obstacle's bounding circle at
//! time `k dt`. Computed once per ω (O(steps x obstacles)), these let every sample certify the
//! free part of its trajectory with a scan of additions and comparisons ([`certified_until`])
//! instead of the sequential bound tracing, whose every step waits for a square root and a
//! division. A child of [`super`] for its scratch and per-cycle constants.
//!
//! Exactness: a segment is certified only when its lower bound is at least the threshold, and
//! every bound has [`slack`] subtracted, far more than the rounding of the positions and of the
//! exact tests, so a certified segment is one that the exact tests (and the bound tracing they
//! replace) also find clear: the first contact found is the same.

use super::{EvalConfig, Scratch, pose_point};
use crate::geometry::{Point2, norm};
use crate::local::dwa::fmax;
use crate::local::dwa::index::StaticQuery;
use crate::local::obstacles::DynamicObstacle;

/// The slack (m) subtracted from every family bound: 1 nm plus 1e-12 of the start's
/// coordinates, against rounding errors of about 1e-16 of them.
fn slack(start: Point2) -> f64 {
    1e-9 + 1e-12 * (start.x.abs() + start.y.abs())
}

/// Computes the family bounds of the current ω (unit path in `sc.unit`) for the linear
/// velocities `v_lo <= v_hi`: `sc.family_static[k]` for the static obstacles, and for the j-th
/// moving obstacle that is not hypothetical `sc.family_dynamic[j (steps + 1) + k]` (distance to
/// its bounding circle). Call [`reserve`] once per cycle first.
pub(super) fn prepare(
    q: &StaticQuery<'_>,
    dynamic: &[DynamicObstacle],
    cfg: &EvalConfig,
    v_lo: f64,
    v_hi: f64,
    sc: &mut Scratch,
) {
    let n = cfg.steps;
    let slack = slack(cfg.start);
    let step_mid = 0.5 * (v_lo + v_hi) * cfg.dt;
    let half_spread = 0.5 * (v_hi - v_lo).abs() * cfg.dt;
    let unit = &sc.unit[..=n];
    for (k, (u, out)) in unit
        .iter()
        .zip(sc.family_static[..=n].iter_mut())
        .enumerate()
    {
        let m = pose_point(cfg.start, step_mid, *u);
        let h = half_spread * norm(u.x, u.y) + slack;
        let lb = q.lower_bound(m);
        // Every sample starts at the robot, whose clearance is known (capped: still a bound).
        *out = if k == 0 {
            fmax(lb, cfg.start_clearance) - slack
        } else {
            lb - h
        };
    }
    let moving = dynamic.iter().filter(|o| !o.hypothetical);
    for (o, fam) in moving.zip(sc.family_dynamic.chunks_exact_mut(n + 1)) {
        let circ = o.shape.bounding_radius_m();
        for ((u, t), out) in unit.iter().zip(&sc.times).zip(fam.iter_mut()) {
            let m = pose_point(cfg.start, step_mid, *u);
            let r = o.relative(m, *t);
            *out = norm(r.x, r.y) - circ - (half_spread * norm(u.x, u.y) + slack);
        }
    }
}

/// Sizes the dynamic family buffer for this cycle's moving obstacles (allocates only when a
/// cycle has more of them than any before).
pub(super) fn reserve(dynamic: &[DynamicObstacle], steps: usize, sc: &mut Scratch) {
    let count = dynamic.iter().filter(|o| !o.hypothetical).count();
    sc.family_dynamic.clear();
    sc.family_dynamic.resize(count * (steps + 1), 0.0);
}

/// The first step `k >= from` (at most `n`) whose segment to `k + 1` the family bounds `fam` do
/// not certify farther than `thr` from the obstacle, for a point that moves at most `step_m`
/// per step: the midpoint rule `(b_k + b_{k+1} - step) / 2 >= thr` (the segment's points are
/// within `step / 2` of one of its ends, along the way).
#[inline]
pub(super) fn certified_until(fam: &[f64], from: usize, n: usize, thr: f64, step_m: f64) -> usize {
    let need = 2.0 * thr + step_m;
    let mut k = from;
    while k < n && fam[k] + fam[k + 1] >= need {
        k += 1;
    }
    k
}
