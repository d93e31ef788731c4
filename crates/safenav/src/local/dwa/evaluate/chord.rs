//! Several steps of a sample's static trace cleared by one exact segment query along their
//! chord. Threading a gap, the robot's path runs just clear of the contact threshold: no bound
//! reaches a step past it, so the trace asks an exact clearance at nearly every pose (most of a
//! clutter cycle). A path that keeps a few mm more than the threshold over several steps is
//! cleared by one query of its chord instead, the deviation of the path from the chord added to
//! the threshold. A child of [`super`] for its scratch and per-cycle constants.

use super::{EvalConfig, Known, Sample, pose_point};
use crate::geometry::Point2;
use crate::local::dwa::fmax;
use crate::local::dwa::index::StaticQuery;

/// Most steps one chord clears (fewer where the chord would be longer than a cell: the chord
/// test, [`StaticQuery::chord_clear`], answers a segment up to a cell long from the column
/// profile).
pub(super) const CHORD_STEPS: usize = 8;

/// Fewest steps worth a chord query (it costs about as much as an exact point query).
const MIN_CHORD_STEPS: usize = 4;

/// Whether a chord of sample `s` may clear enough steps to pay: [`MIN_CHORD_STEPS`] of them fit
/// in a cell ([`chord_clear_steps`] takes chords no longer than a cell).
pub(super) fn chords_may_pay(q: &StaticQuery<'_>, s: &Sample) -> bool {
    s.len > 0.0 && q.resolution_m() * (1.0 - 1e-9) >= MIN_CHORD_STEPS as f64 * s.len
}

/// Per ω: the deviation of the unit path from its chords of m steps ([`chord_deviation`]),
/// computed when first asked for and shared by the samples of the ω (their paths are the same
/// unit path scaled by `v dt`) and by the chords' starts (the unit path from pose k is the one
/// from pose 0 turned by `k ω dt`).
#[derive(Debug, Clone, Default)]
pub(super) struct ChordCache {
    /// Per chord length m: the ω stamp it was computed under, and the deviation.
    deviation: Vec<(u32, f64)>,
    /// Per step k: the ω stamp under which a chord from pose k failed. The samples of an ω
    /// differ only in speed, so the next sample's chord from there would mostly fail too (a
    /// path heading into a wall: a hundred failed queries a cycle in the benchmark's cruise
    /// case, none succeeding); it is not asked.
    failed: Vec<u32>,
    /// The current ω's stamp (0: none yet, so the zeroed entries are never current).
    stamp: u32,
}

impl ChordCache {
    /// A new ω: every cached deviation is stale (a stamp, not a reset of the table).
    pub(super) fn next_omega(&mut self, steps: usize) {
        let len = CHORD_STEPS + 1;
        if self.deviation.len() != len || self.failed.len() != steps + 1 {
            self.deviation.clear();
            self.deviation.resize(len, (0, 0.0));
            self.failed.clear();
            self.failed.resize(steps + 1, 0);
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            // Wrapped around: old entries could carry the new stamp.
            self.deviation.fill((0, 0.0));
            self.failed.fill(0);
            self.stamp = 1;
        }
    }
}

/// An upper bound of the largest distance of the unit path's points `U_j`, `k < j < k + m`,
/// from the chord `U_k U_{k+m}` (unit-path units; the steps between them are no farther:
/// the distance to a segment is convex along a segment), for any `k`: the unit path from pose k
/// is the one from pose 0 turned by `k ω dt` (`U_{k+j} - U_k = R(k ω dt) (U_j - U_0)`), so the
/// deviation from pose 0 is every start's, and [`chord_slack`] covers the rounding.
fn chord_deviation(unit: &[Point2], m: usize) -> f64 {
    let (a, b) = (unit[0], unit[m]);
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    let mut worst2 = 0.0f64;
    for u in &unit[1..m] {
        let (px, py) = (u.x - a.x, u.y - a.y);
        let t = if len2 > 0.0 {
            ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (ex, ey) = (px - t * dx, py - t * dy);
        worst2 = fmax(worst2, ex * ex + ey * ey);
    }
    worst2.sqrt() * (1.0 + 1e-9)
}

/// What [`chord_deviation`] leaves for the rounding of the unit path's points up to pose
/// `k + m` and of the projection: the coordinates are at most `k + m`, and their rounding
/// (about 1e-16 of them per step, accumulated over at most the horizon's steps) far below 1e-12
/// of them.
fn chord_slack(k: usize, m: usize) -> f64 {
    1e-12 * (k + m) as f64
}

/// Steps from pose `k` on that one exact query of the chord from pose k to pose k + m clears
/// of the threshold `s.thr`, or 0 (the chord too close, or too few steps left); `e0_exact` is the
/// exact clearance at pose k (capped at the sample's cap), or negative when not known.
///
/// The sample's poses are `start + v dt U_j`, so its path from pose k to pose k + m lies within
/// `h = |v dt| dev` of the chord ([`chord_deviation`]). Clearance is 1-Lipschitz: where the
/// chord is at least `thr + h + slack` clear, every step's segment is more than the slack
/// (which covers the rounding of the positions and of `dev`) clear of `thr`, so its own test
/// (by bounds, or exactly) finds it clear, and skipping the steps changes no contact.
#[allow(clippy::too_many_arguments)] // the trace's state it reads
pub(super) fn chord_clear_steps(
    q: &StaticQuery<'_>,
    cache: &mut ChordCache,
    unit: &[Point2],
    known: &[Known],
    cfg: &EvalConfig,
    s: &Sample,
    k: usize,
    (e0_exact, prev_exact): (f64, f64),
) -> usize {
    let n = cfg.steps;
    if s.len <= 0.0 {
        return 0;
    }
    // Steps whose chord (no longer than the steps' arc) fits in a cell.
    let per_cell = (q.resolution_m() / s.len * (1.0 - 1e-9)) as usize;
    let m = CHORD_STEPS.min(per_cell).min(n.saturating_sub(k));
    if m < MIN_CHORD_STEPS {
        return 0;
    }
    let stamp = cache.stamp;
    if cache.failed.get(k).is_none_or(|&f| f == stamp) {
        return 0;
    }
    let dev = match cache.deviation.get_mut(m) {
        Some((st, d)) if *st == stamp => *d,
        Some(entry) => {
            let d = chord_deviation(unit, m);
            *entry = (stamp, d);
            d
        }
        None => return 0,
    } + chord_slack(k, m);
    let need = s.thr + s.step_m.abs() * dev * (1.0 + 1e-9) + cfg.known_slack;
    // Queries spared (a chord not asked leaves its steps to their own tests, so these only
    // save work): where the exact clearance at pose k, or an upper bound at pose k + m, falls
    // short of `need`, the chord would fail (a capped value is at least the cap, far above
    // `need`); where the last step's clearance, extrapolated over the chord, falls short, it
    // most likely would (a path closing on a wall: the benchmark's cruise case).
    if e0_exact >= 0.0 && e0_exact < need {
        return 0;
    }
    if e0_exact >= 0.0
        && prev_exact >= 0.0
        && e0_exact + (e0_exact - prev_exact) * (m as f64) < need
    {
        return 0;
    }
    let end = pose_point(cfg.start, s.step_m, unit[k + m]);
    if known[k + m].upper_below(end, cfg.known_slack, need) {
        return 0;
    }
    let a = pose_point(cfg.start, s.step_m, unit[k]);
    let b = pose_point(cfg.start, s.step_m, unit[k + m]);
    if q.chord_clear(a, b, need) {
        m
    } else {
        cache.failed[k] = stamp;
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::point_segment_distance;
    use crate::local::dwa::evaluate::unit_path;

    /// The deviation measured from pose 0 bounds the chord from every other start: the unit
    /// path's points from pose k stay within it (with the rounding slack) of their chord, for
    /// any yaw, turn rate and period, and it is tight (the paths are arcs: every start's
    /// deviation is the same up to rounding).
    #[test]
    fn the_deviation_from_pose_zero_bounds_every_start() {
        let steps = 60;
        let mut unit = vec![Point2::default(); steps + 1];
        let mut rng = crate::rng::seeded(7);
        let mut rnd = || crate::rng::unit_f64(&mut rng);
        let (mut checked, mut tight) = (0, 0);
        for _ in 0..300 {
            let yaw = (rnd() - 0.5) * 14.0;
            let w = (rnd() - 0.5) * 6.0;
            let dt = 0.02 + 0.2 * rnd();
            unit_path(yaw, w, dt, &mut unit);
            for m in 2..=CHORD_STEPS {
                let dev = chord_deviation(&unit, m);
                for k in 0..=steps - m {
                    let (a, b) = (unit[k], unit[k + m]);
                    let worst = (k + 1..k + m)
                        .map(|j| point_segment_distance(unit[j], a, b))
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= dev + chord_slack(k, m),
                        "yaw {yaw} w {w} dt {dt} k {k} m {m}: {worst} > {dev}"
                    );
                    checked += 1;
                    tight += usize::from(worst >= dev * (1.0 - 1e-6));
                }
            }
        }
        assert!(tight * 10 > checked * 9, "{tight} of {checked} tight");
    }
}
