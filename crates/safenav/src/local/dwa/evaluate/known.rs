//! What one sample's static trace leaves for the samples after it: the clearance it computed at
//! each pose, a bound for theirs. A child of [`super`].

use super::EvalConfig;
use crate::geometry::{Point2, norm};

/// An exact static clearance computed at a pose of one sample, which bounds the clearance at
/// any position `p` (clearance is 1-Lipschitz): within `|p - at|` of it. A sample's pose k
/// reads the value last computed at pose k of its ω's previous v, or of its v's previous ω
/// ([`previous_omega_is_nearer`]), and decides most of its contact tests from it without an
/// exact query of its own.
#[derive(Debug, Clone, Copy)]
pub(super) struct Known {
    /// `min(exact clearance, cap)`, or -1 for none.
    pub(super) value: f64,
    /// Where it was computed.
    pub(super) at: Point2,
    /// `v dt` (m) of the sample it was computed for (the per-ω rows bound by it).
    pub(super) step_m: f64,
    /// `value` is below its cap, i.e. exact (else only a lower bound).
    pub(super) exact: bool,
}

impl Known {
    pub(super) const NONE: Self = Self {
        value: -1.0,
        at: Point2 { x: 0.0, y: 0.0 },
        step_m: 0.0,
        exact: false,
    };

    /// (lower, upper) bounds of the clearance at `p` from this value (`slack`:
    /// [`super::EvalConfig::known_slack`], which covers the rounding of the positions); (0, ∞)
    /// for none.
    #[inline]
    pub(super) fn bounds(&self, p: Point2, slack: f64) -> (f64, f64) {
        if self.value < 0.0 {
            return (0.0, f64::INFINITY);
        }
        self.at_distance(norm(p.x - self.at.x, p.y - self.at.y) * (1.0 + 1e-9) + slack)
    }

    /// [`Known::bounds`] at pose `k` of a sample of the same ω with step `step_m`: its position
    /// `start + step_m U_k` is `|Δ step| |U_k| <= |Δ step| k` from where the value was computed
    /// (the per-ω rows: the same bounds or looser, without the distance's square root).
    #[inline]
    pub(super) fn bounds_same_omega(&self, step_m: f64, k: usize, slack: f64) -> (f64, f64) {
        if self.value < 0.0 {
            return (0.0, f64::INFINITY);
        }
        // (`k (1 + 1e-9)` first: it does not wait for the row's load, one product less on the
        // trace's critical path.)
        self.at_distance((step_m - self.step_m).abs() * (k as f64 * (1.0 + 1e-9)) + slack)
    }

    /// The bounds of the clearance `d` (m, the rounding allowance included) from where this
    /// value was computed.
    #[inline(always)]
    fn at_distance(&self, d: f64) -> (f64, f64) {
        let upper = if self.exact {
            self.value + d
        } else {
            f64::INFINITY
        };
        (self.value - d, upper)
    }

    /// Whether the upper bound of [`Known::bounds`] at `p` falls below `need` (m), without the
    /// distance's square root: for a filter that only spares work (its answer may differ from
    /// the bound's comparison within rounding, never by more).
    #[inline]
    pub(super) fn upper_below(&self, p: Point2, slack: f64, need: f64) -> bool {
        let room = need - self.value - slack;
        if !self.exact || self.value < 0.0 || room <= 0.0 {
            return false;
        }
        let (dx, dy) = (p.x - self.at.x, p.y - self.at.y);
        const GROWTH2: f64 = (1.0 + 1e-9) * (1.0 + 1e-9);
        (dx * dx + dy * dy) * GROWTH2 < room * room
    }

    /// An exact value short of `floor` (m): the pose it was computed at could not skip a step
    /// from it.
    #[inline]
    pub(super) fn within_step(&self, floor: f64) -> bool {
        self.exact && self.value < floor
    }
}

/// One cycle's [`Known`] values: rows of `steps + 1`, one a pose. Row 0 is shared by the
/// samples of an ω (cleared for each); rows `1..` are one a v sample, kept from ω to ω, where
/// the previous ω's pose is the nearer ([`previous_omega_is_nearer`]).
#[derive(Debug, Clone, Default)]
pub(super) struct KnownRows {
    values: Vec<Known>,
    row_len: usize,
    per_v: bool,
    /// The current sample's row (its first index).
    row: usize,
}

impl KnownRows {
    /// Room for every cycle of up to `max_v_samples` v samples of `steps` steps: no cycle
    /// allocates.
    pub(super) fn with_capacity(steps: usize, max_v_samples: usize) -> Self {
        Self {
            values: Vec::with_capacity((max_v_samples + 1) * (steps + 1)),
            ..Self::default()
        }
    }

    /// A cycle sampling `v` × `w` (every value cleared; grown once to the most v samples a
    /// cycle takes, so later cycles do not allocate).
    pub(super) fn new_cycle(&mut self, cfg: &EvalConfig, v: &[f64], w: &[f64]) {
        self.row_len = cfg.steps + 1;
        self.per_v = previous_omega_is_nearer(cfg, v, w);
        // Row 0 only where the rows are per ω (clearing the per-v rows too wrote 26 kB a
        // benchmark cycle for nothing).
        let rows = if self.per_v { v.len() + 1 } else { 1 };
        self.values.clear();
        self.values.resize(rows * self.row_len, Known::NONE);
        self.row = 0;
    }

    /// The next ω of the cycle.
    pub(super) fn next_omega(&mut self) {
        if !self.per_v {
            self.values[..self.row_len].fill(Known::NONE);
        }
    }

    /// The sample of the `j`-th v of the current ω.
    pub(super) fn next_sample(&mut self, j: usize) {
        self.row = if self.per_v {
            (j + 1) * self.row_len
        } else {
            0
        };
    }

    /// Whether the rows are kept per v from ω to ω (the values then bound by position, else by
    /// [`Known::bounds_same_omega`]).
    pub(super) fn per_v(&self) -> bool {
        self.per_v
    }

    /// The current sample's row, one value a pose.
    pub(super) fn current(&mut self) -> &mut [Known] {
        &mut self.values[self.row..self.row + self.row_len]
    }
}

/// Whether every pose k of a sample `(v, ω)` is nearer pose k of `(v, ω')`, the previous ω of
/// the cycle, than pose k of `(v', ω)`, the previous v: the samples then keep their values one
/// row a v, carried from ω to ω, else one row an ω, shared by its v's.
///
/// Pose k is `start + v dt U_k`: `|Δv| dt |U_k|` (about `|Δv| dt k`) from the previous v's, and
/// `|v| dt |U_k - U'_k|` (about `|v| dt² k² |Δω| / 2`) from the previous ω's, whose ratio grows
/// with k: the last pose decides. At the clutter robot's slow speeds through a gap the
/// previous ω's pose is the nearer (a fraction of a mm at mid-horizon, against a mm), and the
/// path keeps only a few mm: its values decide most steps, the previous v's few (a fifth of
/// the heavy cycles' instructions, `bench clutter` no-map runs); at speed with a coarse ω axis
/// (the `samples_20x20` benchmark) it is the other way. Either way the values bound with their
/// true distance: this chooses work, not results.
fn previous_omega_is_nearer(cfg: &EvalConfig, v: &[f64], w: &[f64]) -> bool {
    let (Some(&v_lo), Some(&v_hi), Some(&w_lo), Some(&w_hi)) =
        (v.first(), v.last(), w.first(), w.last())
    else {
        return false;
    };
    if w.len() < 2 {
        return false; // no previous ω
    }
    if v.len() < 2 {
        return true; // no previous v
    }
    let dv = (v_hi - v_lo).abs() / (v.len() - 1) as f64;
    let dw = (w_hi - w_lo).abs() / (w.len() - 1) as f64;
    let k = cfg.steps as f64;
    let top = v_lo.abs().max(v_hi.abs());
    top * cfg.dt * k * dw * 0.5 < dv
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::{Cell, CellState, OccupancyGrid};

    /// The bounds from a value computed elsewhere hold the clearance wherever they are asked
    /// for, and are the value itself (to the slack) where it was computed.
    #[test]
    fn bounds_hold_the_clearance_at_any_position() {
        let mut g = OccupancyGrid::new(30, 25, 0.15, Point2::new(-2.0, 1.0)).unwrap();
        for (x, y) in [
            (5, 5),
            (6, 5),
            (12, 14),
            (12, 13),
            (20, 8),
            (21, 8),
            (3, 20),
        ] {
            g.set(Cell::new(x, y), CellState::Occupied).unwrap();
        }
        let cl = ClearanceMap::new(&g);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 1_000_000) as f64 / 1_000_000.0
        };
        let slack = 1e-9;
        let (mut tight_lo, mut tight_hi) = (0, 0);
        for _ in 0..4000 {
            let at = Point2::new(-2.0 + 4.5 * rnd(), 1.0 + 3.75 * rnd());
            let cap = 0.1 + 0.5 * rnd();
            let e = cl.point_clearance_m(at);
            let known = Known {
                value: e.min(cap),
                at,
                step_m: 0.0,
                exact: e < cap,
            };
            let (lo, hi) = known.bounds(at, slack);
            assert_eq!(lo, e.min(cap) - slack);
            assert!(hi >= e);
            // Nearby and farther positions, up to a metre away.
            let r = [0.001, 0.01, 0.1, 1.0][(rnd() * 4.0) as usize % 4];
            let p = Point2::new(at.x + r * (rnd() - 0.5), at.y + r * (rnd() - 0.5));
            let c = cl.point_clearance_m(p);
            let (lo, hi) = known.bounds(p, slack);
            assert!(lo <= c && c <= hi, "{at:?} -> {p:?}: {lo} <= {c} <= {hi}");
            tight_lo += usize::from(c - lo < 0.02);
            tight_hi += usize::from(hi - c < 0.02);
        }
        assert!(tight_lo > 1000 && tight_hi > 1000, "{tight_lo} {tight_hi}");
        assert_eq!(
            Known::NONE.bounds(Point2::new(0.0, 0.0), slack),
            (0.0, f64::INFINITY)
        );
    }
}
