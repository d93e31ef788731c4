//! The per-ω broad phase against the moving obstacles: for each prediction step, whether any
//! sample of the current ω can come within its contact threshold of a moving obstacle during
//! that step. Every sample's dynamic trace skips the steps it clears by a bit scan, where it
//! otherwise waited on a square root per skip (the samples of one ω pass the same obstacles at
//! nearly the same steps). A child of [`super`] for its scratch.

use super::{EvalConfig, Scratch, StepLen, pose_point};
use crate::geometry::norm;
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::DynamicObstacle;
use crate::shape::ObstacleShape;

/// Steps decided together, when a trace first reaches one of them (a power of two that divides
/// 64, so that a chunk never straddles two mask words).
const CHUNK: usize = 16;

/// The steps of the current ω, per moving obstacle, that a box test cannot clear, for the
/// samples whose `v` lies in `[v_lo, v_hi]` and whose contact threshold is at most `thr_max`;
/// decided [`CHUNK`] steps at a time when a sample's trace first reaches them (traces that stop
/// at an early static contact leave the later steps undecided).
///
/// Pose k of a sample is `start + v dt U_k`, linear in `v`: the positions of every sample of the
/// ω at poses k and k + 1 lie in the box of the four positions of `v_lo` and `v_hi` there, the
/// obstacle's centre during the step in the box of its two centres, so the relative segment of
/// every sample lies in their difference box. A step is cleared when that box keeps
/// `thr_max + slack` from the shape's box (which holds the shape): then every exact test of the
/// step says "clear" (the slack, 1 nm and 1e-12 of the coordinates, is far above the rounding
/// of the positions), and skipping it changes no result.
#[derive(Debug, Clone, Default)]
pub(super) struct DynamicSweep {
    /// `words` words per obstacle, bit k set: step k is open (traced exactly).
    open: Vec<u64>,
    /// `words` words per obstacle, bit k set: step k is decided.
    decided: Vec<u64>,
    /// Per obstacle: the steps before this one are decided and none is open, so a trace that
    /// stops before it has nothing to test (most samples, whose static contact comes first).
    clear_to: Vec<usize>,
    words: usize,
    /// `v dt` (m) of the ω's slowest and fastest samples.
    s_lo: f64,
    s_hi: f64,
    /// The largest contact threshold of the ω's dynamic traces (m).
    thr_max: f64,
    /// [`DynamicSweep::clear_to_horizon`] once asked for this ω.
    horizon_clear: Option<bool>,
}

impl DynamicSweep {
    /// Starts a new ω: every step of every obstacle undecided.
    pub(super) fn reset(
        &mut self,
        dynamic: &[DynamicObstacle],
        cfg: &EvalConfig,
        v: (f64, f64),
        thr: f64,
    ) {
        self.words = cfg.steps.div_ceil(64);
        let len = self.words * dynamic.len();
        self.open.clear();
        self.open.resize(len, 0);
        self.decided.clear();
        self.decided.resize(len, 0);
        // (Hypothetical turns are not traced here: clear throughout.)
        self.clear_to.clear();
        self.clear_to.extend(
            dynamic
                .iter()
                .map(|o| if o.hypothetical { usize::MAX } else { 0 }),
        );
        self.s_lo = v.0 * cfg.dt;
        self.s_hi = v.1 * cfg.dt;
        self.thr_max = thr;
        self.horizon_clear = None;
    }

    /// Whether every step before `to` is decided clear for obstacle `i`.
    #[inline]
    pub(super) fn clear_before(&self, i: usize, to: usize) -> bool {
        self.clear_to.get(i).is_some_and(|&c| c >= to)
    }

    /// The steps before this one are decided clear for obstacle `i`: a trace may start its
    /// scan there (it would find no open step before it).
    #[inline]
    pub(super) fn clear_to(&self, i: usize) -> usize {
        self.clear_to.get(i).copied().unwrap_or(0)
    }

    /// Whether every step before `to` is decided clear for every obstacle.
    #[inline]
    pub(super) fn all_clear_before(&self, to: usize) -> bool {
        self.clear_to.iter().all(|&c| c >= to)
    }

    /// The open steps of obstacle `o` (index `i`) in the first chunk from step `from` on that
    /// has any before `to` (`to <= steps`), deciding the chunks on the way: `(base, bits, end)`,
    /// bit m of `bits` set when step `base + m` is open (every one in `[from, to)`), and `end`
    /// the step after the chunk's last (or `to`), where the scan goes on. A trace walks the
    /// bits of a run of open steps itself, without a call per step.
    #[inline]
    pub(super) fn open_steps(
        sc: &mut Scratch,
        cfg: &EvalConfig,
        i: usize,
        o: &DynamicObstacle,
        from: usize,
        to: usize,
    ) -> Option<(usize, u64, usize)> {
        let base = i * sc.sweep.words;
        let mut k = from;
        while k < to {
            let w = base + k / 64;
            let chunk_start = k - k % CHUNK;
            if sc.sweep.decided[w] >> (chunk_start % 64) & 1 == 0 {
                Self::decide(sc, cfg, o, w, chunk_start);
            }
            let end = (chunk_start + CHUNK).min(to);
            // The chunk's bits from k on (end - k <= CHUNK < 64).
            let bits = (sc.sweep.open[w] >> (k % 64)) & ((1u64 << (end - k)) - 1);
            if bits != 0 {
                let j = k + bits.trailing_zeros() as usize;
                Self::extend_clear(&mut sc.sweep.clear_to[i], from, j);
                return Some((k, bits, end));
            }
            k = end;
        }
        Self::extend_clear(&mut sc.sweep.clear_to[i], from, to);
        None
    }

    /// Whether no sample of the current ω can meet a moving obstacle on any step of the
    /// horizon: every obstacle's steps decided (box tests) to the last and none open; the
    /// answer is kept for the ω's other samples.
    pub(super) fn clear_to_horizon(
        sc: &mut Scratch,
        cfg: &EvalConfig,
        dynamic: &[DynamicObstacle],
    ) -> bool {
        if let Some(clear) = sc.sweep.horizon_clear {
            return clear;
        }
        let n = cfg.steps;
        let mut clear = true;
        for (i, o) in dynamic.iter().enumerate() {
            let from = sc.sweep.clear_to(i);
            if from < n && Self::open_steps(sc, cfg, i, o, from, n).is_some() {
                clear = false;
                break;
            }
        }
        sc.sweep.horizon_clear = Some(clear);
        clear
    }

    /// Steps `[from, to)` were found decided and clear: with `[0, clear_to)` they make one
    /// clear run when they meet it.
    #[inline]
    fn extend_clear(clear_to: &mut usize, from: usize, to: usize) {
        if from <= *clear_to && to > *clear_to {
            *clear_to = to;
        }
    }

    /// The box tests of the chunk of steps from `start` against `o` (mask word `w`).
    #[inline(never)]
    fn decide(sc: &mut Scratch, cfg: &EvalConfig, o: &DynamicObstacle, w: usize, start: usize) {
        let n = cfg.steps;
        let end = (start + CHUNK).min(n);
        let (unit, times, sw) = (&sc.unit, &sc.times, &mut sc.sweep);
        let h = match o.shape {
            ObstacleShape::Square { half_side_m } => half_side_m,
            ObstacleShape::Disc { radius_m } => radius_m,
        };
        let far = o.position_at(times[n]);
        // Coordinates up to `scale`: their rounding is about 1e-16 of it, the slack 1e-12.
        let scale = cfg.start.x.abs()
            + cfg.start.y.abs()
            + (sw.s_lo.abs() + sw.s_hi.abs()) * n as f64
            + o.position.x.abs()
            + o.position.y.abs()
            + far.x.abs()
            + far.y.abs()
            + h;
        let limit = sw.thr_max + 1e-9 + 1e-12 * scale;
        let limit2 = limit * limit;
        let at = |k: usize| {
            (
                pose_point(cfg.start, sw.s_lo, unit[k]),
                pose_point(cfg.start, sw.s_hi, unit[k]),
                o.position_at(times[k]),
            )
        };
        // A distance bound first, as a sample's trace skips: the ω's poses at `start` lie
        // within `R` of the middle one, and each step moves a sample's point relative to the
        // obstacle by at most its longest step plus the obstacle's (far from the obstacle,
        // this clears the chunk without box tests).
        let u = unit[start];
        let (s_mid, half) = (0.5 * (sw.s_lo + sw.s_hi), 0.5 * (sw.s_hi - sw.s_lo).abs());
        let r = half * norm(u.x, u.y) * (1.0 + 1e-9);
        let rel = o.relative(pose_point(cfg.start, s_mid, u), times[start]);
        let speed = norm(o.velocity_m_s.x, o.velocity_m_s.y);
        let rel_step =
            StepLen::new(fmax(sw.s_lo.abs(), sw.s_hi.abs()) + speed * cfg.dt * (1.0 + 1e-9));
        let free = norm(rel.x, rel.y) - o.shape.bounding_radius_m() - r - limit;
        let first = start + rel_step.within(free).min(end - start);
        let (mut a0, mut b0, mut c0) = at(first);
        let mut open = 0u64;
        for k in first..end {
            let (a1, b1, c1) = at(k + 1);
            // The relative box [min p - max c, max p - min c] against the shape's box [-h, h].
            let gap = |p: [f64; 4], c0: f64, c1: f64| {
                let pmin = fmin(fmin(p[0], p[1]), fmin(p[2], p[3]));
                let pmax = fmax(fmax(p[0], p[1]), fmax(p[2], p[3]));
                fmax(fmax(pmin - fmax(c0, c1) - h, fmin(c0, c1) - pmax - h), 0.0)
            };
            let gx = gap([a0.x, a1.x, b0.x, b1.x], c0.x, c1.x);
            let gy = gap([a0.y, a1.y, b0.y, b1.y], c0.y, c1.y);
            // Cleared only by a true comparison: NaN stays open.
            let clear = gx * gx + gy * gy >= limit2;
            if !clear {
                open |= 1 << (k % 64);
            }
            (a0, b0, c0) = (a1, b1, c1);
        }
        let chunk = ((1u64 << (end - start)) - 1) << (start % 64);
        sw.open[w] |= open;
        sw.decided[w] |= chunk;
    }
}
