//! The per-ω part of passive safety ([`PassiveFan`]): which moving obstacles no sample of
//! the current ω can meet while braking or at rest, decided once from bounds that hold for all
//! of them. A child of [`super`] for its braking model and of `evaluate` for the scratch.

use super::super::{EvalConfig, Scratch};
use super::{abs_speed_range, ceil_steps};
use crate::geometry::{Point2, Rect, norm};
use crate::local::dwa::index::square_segment_distance;
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::DynamicObstacle;
use crate::shape::ObstacleShape;

/// The moving obstacles that no sample of the current ω can meet while braking or at rest,
/// decided once per ω from bounds that hold for every sample of it (its `v` in `[v_lo, v_hi]`):
/// [`super::brakes_safely`] skips them, and where all are skipped it has nothing to do. Most
/// samples of a cycle are passively safe with room to spare, and the samples of one ω brake
/// along nearly the same arc.
///
/// An obstacle is skipped when both hold, with 1 nm (and 1e-12 of the coordinates) of slack
/// above the rounding of the positions, so that every exact test the sample would make says
/// "clear" and the result is the one the sample's own trace finds:
/// - while the robot moves (at most `arc_total` from the start, by `t_stop`), the obstacle's
///   centre stays within `|u| t_stop` of where it is now (of its hypothetical turns too): the
///   start's distance to it, less both, keeps the threshold;
/// - at rest (not for a hypothetical obstacle), the box of the rest positions of all samples
///   keeps the threshold from the obstacle's path over `[t_stop, t_end]` of all samples.
#[derive(Debug, Clone, Default)]
pub(in crate::local::dwa::evaluate) struct PassiveFan {
    /// `(v_lo, v_hi, threshold)` of the current ω until it is decided (on its first sample
    /// that needs passive safety).
    pending: Option<(f64, f64, f64)>,
    /// Per obstacle: skipped for the current ω.
    pub(super) clear: Vec<bool>,
    /// Per obstacle: no sample of the current ω can meet it while braking (its rest is left to
    /// each sample; [`braking_clear`]).
    pub(super) moving: Vec<bool>,
    /// Every obstacle is skipped.
    pub(super) all: bool,
}

impl PassiveFan {
    /// Starts a new ω, decided when first needed ([`Self::ensure`]).
    pub(in crate::local::dwa::evaluate) fn reset(&mut self, v_lo: f64, v_hi: f64, thr_max: f64) {
        self.pending = Some((v_lo, v_hi, thr_max));
        self.all = false;
    }

    /// Decides the current ω unless done.
    #[inline]
    pub(in crate::local::dwa::evaluate) fn ensure(
        sc: &mut Scratch,
        dynamic: &[DynamicObstacle],
        cfg: &EvalConfig,
    ) {
        if let Some((v_lo, v_hi, thr)) = sc.passive_fan.pending.take() {
            Self::decide(sc, dynamic, cfg, v_lo, v_hi, thr);
        }
    }

    fn decide(
        sc: &mut Scratch,
        dynamic: &[DynamicObstacle],
        cfg: &EvalConfig,
        v_lo: f64,
        v_hi: f64,
        thr: f64,
    ) {
        let n = cfg.steps;
        let fan = &mut sc.passive_fan;
        fan.clear.clear();
        fan.clear.resize(dynamic.len(), false);
        fan.moving.clear();
        fan.moving.resize(dynamic.len(), false);
        let (va_min, va_max) = abs_speed_range(v_lo, v_hi);
        let t_stop_min = cfg.period + va_min / cfg.decel;
        let t_stop_max = cfg.period + va_max / cfg.decel;
        let t_end_max = t_stop_max + cfg.rest_s;
        let arc_max = va_max * cfg.period + va_max * va_max / (2.0 * cfg.decel);
        // The rest position is on the unit path at `kf = (T + |v| / 2 v̇_b) / dt` (a pose
        // index; the sample's `arc / (|v| dt)`, equal but for rounding, and capped at `n`),
        // interpolated between its poses, scaled by `v dt`. `U` is piecewise linear, so over
        // `[kf(|v|min), kf(|v|max)]` it stays in the box of its values at the two ends and at
        // the poses between; it is 1-Lipschitz in the index, so the rounding of `kf` moves a
        // sample's point by about 1e-15 of a step, which the box's growth `grow` (1 nm and
        // 1e-12 of the coordinates) covers with the products' and sums' rounding. (The whole
        // poses a step either side, as before, made the box about three steps long.)
        let kf = |va: f64| fmin((cfg.period + va / (2.0 * cfg.decel)) / cfg.dt, n as f64);
        let (kf_lo, kf_hi) = (kf(va_min), kf(va_max));
        let (mut ux0, mut uy0, mut ux1, mut uy1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        let mut add = |u: Point2| {
            (ux0, uy0) = (fmin(ux0, u.x), fmin(uy0, u.y));
            (ux1, uy1) = (fmax(ux1, u.x), fmax(uy1, u.y));
        };
        if n > 0 && kf_lo >= 0.0 && kf_hi >= kf_lo {
            let unit = &sc.unit[..=n];
            // In `[0, n]`: truncation is floor, through i64.
            let at = |kf: f64| {
                let k = (kf as i64 as usize).min(n - 1);
                let f = kf - k as f64;
                let (u0, u1) = (unit[k], unit[k + 1]);
                Point2::new(u0.x + (u1.x - u0.x) * f, u0.y + (u1.y - u0.y) * f)
            };
            add(at(kf_lo));
            add(at(kf_hi));
            for &u in &unit[(kf_lo as i64 as usize + 1).min(n)..=kf_hi as i64 as usize] {
                add(u);
            }
        } else {
            // No steps (or, inputs being validated, never: not a number): every pose.
            for &u in &sc.unit[..=n] {
                add(u);
            }
        }
        let grow =
            1e-9 + 1e-12 * (1.0 + cfg.start.x.abs() + cfg.start.y.abs() + arc_max + n as f64);
        (ux0, uy0, ux1, uy1) = (ux0 - grow, uy0 - grow, ux1 + grow, uy1 + grow);
        let (s_lo, s_hi) = (v_lo * cfg.dt, v_hi * cfg.dt);
        let span = |a: f64, b: f64| {
            let c = [s_lo * a, s_lo * b, s_hi * a, s_hi * b];
            (
                fmin(fmin(c[0], c[1]), fmin(c[2], c[3])),
                fmax(fmax(c[0], c[1]), fmax(c[2], c[3])),
            )
        };
        let ((x0, x1), (y0, y1)) = (span(ux0, ux1), span(uy0, uy1));
        let rest_box = Rect {
            min: Point2::new(cfg.start.x + x0, cfg.start.y + y0),
            max: Point2::new(cfg.start.x + x1, cfg.start.y + y1),
        };
        let mut all = true;
        let unit = &sc.unit[..=n];
        for ((o, clear), moving_ok) in dynamic
            .iter()
            .zip(fan.clear.iter_mut())
            .zip(fan.moving.iter_mut())
        {
            let circ = o.shape.bounding_radius_m();
            let speed = norm(o.velocity_m_s.x, o.velocity_m_s.y);
            let gap = norm(cfg.start.x - o.position.x, cfg.start.y - o.position.y);
            let scale = 1.0
                + cfg.start.x.abs()
                + cfg.start.y.abs()
                + o.position.x.abs()
                + o.position.y.abs()
                + speed * t_end_max
                + arc_max;
            let slack = 1e-9 + 1e-12 * scale;
            let moving = gap - circ - thr - arc_max - speed * t_stop_max >= slack;
            let rest = o.hypothetical || {
                let (a, b) = (o.position_at(t_stop_min), o.position_at(t_end_max));
                rest_keeps(&rest_box, (a, b), circ, thr, slack)
            };
            // The single bound above assumes the robot and the obstacle close in head on
            // over the whole stop; step by step they rarely do.
            *moving_ok = moving || braking_clear(unit, cfg, o, (v_lo, v_hi), thr, slack);
            // (A hypothetical turn is skipped on the single bound alone, as before: its check
            // at rest is the sample's.)
            *clear = if o.hypothetical {
                moving
            } else {
                *moving_ok && rest
            };
            all &= *clear;
        }
        fan.all = all;
    }
}

/// Whether no sample of an ω (`v` in `[v_lo, v_hi]`, unit path `unit`) comes within `thr`
/// (with `slack`, see [`PassiveFan`]) of `o` on any step of its braking motion, so that each
/// step test of [`super::brakes_safely`] would say "clear".
///
/// A sample tests step j (`j < ceil(t_stop / dt)`) from its position at `t0 = j dt` to the
/// one at `t1 = min((j + 1) dt, t_stop)`, against the obstacle during `[t0, t1]`. Its position
/// at `t` is `start + v dt U(κ)`, `U` the unit path interpolated at the pose index `κ = arc(t) /
/// (|v| dt)`, which grows with `t` and with `|v|` (holding: `t / dt`; braking: `(T + τ - v̇_b
/// τ² / 2|v|) / dt` for the braking time `τ`, or `(T + |v| / 2v̇_b) / dt` once stopped). So on
/// step j every sample is within the box of `U` over the poses from `κ(|v|_min, j dt)` to
/// `κ(|v|_max, (j + 1) dt)` (a pose more on either side for rounding), scaled by `v dt` over the
/// ω, and the obstacle within the box of its centres at the step's ends (of its reach, for a
/// hypothetical turn); the step is clear when the difference box keeps `thr + slack` from the
/// shape's box, the first test of every exact one.
fn braking_clear(
    unit: &[Point2],
    cfg: &EvalConfig,
    o: &DynamicObstacle,
    (v_lo, v_hi): (f64, f64),
    thr: f64,
    slack: f64,
) -> bool {
    let n = unit.len() - 1;
    let (va_min, va_max) = abs_speed_range(v_lo, v_hi);
    let t_stop_min = cfg.period + va_min / cfg.decel;
    // The most steps any sample tests: its count grows with its stopping time.
    let steps = ceil_steps((cfg.period + va_max / cfg.decel) / cfg.dt, 4 * n.max(1));
    // (A product by the reciprocal: within a few ulps of the sample's quotient, and the
    // poses taken reach one further on either side.)
    let pose_index = |va: f64, inv: f64, t: f64| {
        if va <= 0.0 {
            return 0.0; // at the start: the unit path's first pose
        }
        let a = if t <= cfg.period {
            va * t
        } else {
            let tb = fmin(t - cfg.period, va / cfg.decel);
            va * cfg.period + va * tb - 0.5 * cfg.decel * tb * tb
        };
        a * inv
    };
    let inv = |va: f64| if va > 0.0 { 1.0 / (va * cfg.dt) } else { 0.0 };
    let (inv_min, inv_max) = (inv(va_min), inv(va_max));
    let h = match o.shape {
        ObstacleShape::Square { half_side_m } => half_side_m,
        ObstacleShape::Disc { radius_m } => radius_m,
    };
    let limit = thr + slack;
    let (s_lo, s_hi) = (v_lo * cfg.dt, v_hi * cfg.dt);
    let speed = (o.velocity_m_s.x.abs(), o.velocity_m_s.y.abs());
    let u_abs = norm(speed.0, speed.1);
    let mut j = 0;
    while j < steps {
        let t0 = fmin(j as f64 * cfg.dt, t_stop_min);
        let t1 = (j + 1) as f64 * cfg.dt;
        let (kf0, kf1) = (
            pose_index(va_min, inv_min, t0),
            pose_index(va_max, inv_max, t1),
        );
        let ordered = kf0 >= 0.0 && kf1 >= kf0;
        if !ordered {
            return false; // not a number: undecided
        }
        // Truncation is floor here (non-negative), without libm; capped at `n` first (the
        // indices are capped there anyway) so that it can go through i64, one conversion
        // instruction.
        let nf = n as f64;
        let k0 = (fmin(kf0, nf) as i64 as usize).saturating_sub(1).min(n);
        let k1 = (fmin(kf1, nf) as i64 as usize).saturating_add(2).min(n);
        let (mut ux0, mut uy0, mut ux1, mut uy1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for u in &unit[k0..=k1] {
            (ux0, uy0) = (fmin(ux0, u.x), fmin(uy0, u.y));
            (ux1, uy1) = (fmax(ux1, u.x), fmax(uy1, u.y));
        }
        let span = |a: f64, b: f64| {
            let c = [s_lo * a, s_lo * b, s_hi * a, s_hi * b];
            (
                fmin(fmin(c[0], c[1]), fmin(c[2], c[3])),
                fmax(fmax(c[0], c[1]), fmax(c[2], c[3])),
            )
        };
        let ((px0, px1), (py0, py1)) = (span(ux0, ux1), span(uy0, uy1));
        let ((cx0, cx1), (cy0, cy1)) = if o.hypothetical {
            // Anywhere on `c ± u t` by t1.
            let (rx, ry) = (speed.0 * t1, speed.1 * t1);
            (
                (o.position.x - rx, o.position.x + rx),
                (o.position.y - ry, o.position.y + ry),
            )
        } else {
            let (a, b) = (o.position_at(t0), o.position_at(t1));
            (
                (fmin(a.x, b.x), fmax(a.x, b.x)),
                (fmin(a.y, b.y), fmax(a.y, b.y)),
            )
        };
        // The relative box [start + p - c] against the shape's box [-h, h]²; a true comparison
        // clears (NaN does not).
        let gap = |p0: f64, p1: f64, c0: f64, c1: f64| fmax(fmax(p0 - c1 - h, c0 - p1 - h), 0.0);
        let gx = gap(cfg.start.x + px0, cfg.start.x + px1, cx0, cx1);
        let gy = gap(cfg.start.y + py0, cfg.start.y + py1, cy0, cy1);
        let g2 = gx * gx + gy * gy;
        let clear = g2 >= limit * limit;
        if !clear {
            return false;
        }
        // (The larger of the two gaps, not their norm: at most the box's distance, so it
        // certifies no more, and the square root and the division, on the critical path from
        // one box to the next, were a fifth of this function's time; a few more boxes cost
        // less.)
        let free = fmax(gx, gy) - limit;
        // Far from the obstacle one box clears several steps. The box holds every sample's
        // point relative to it at `t1`; after `t1` no sample drives faster than the fastest
        // does at `t1`, `v1` (its speed is the highest at every moment, and only falls while
        // braking), and the obstacle (or the reach of a hypothetical turn) moves at `|u|`. So
        // the next `m` steps stay clear while `(v1 + |u|) m dt` keeps within `free`, less
        // `slack` for the rounding of the speeds (the factors as `StepLen::within`'s). (The
        // full speed `|v|max` in place of `v1`, as before, cleared fewer steps per box near
        // the stop: 11 boxes a call instead of 5, `samples_20x20 safenav cruise`.)
        let v1 = if t1 <= cfg.period {
            va_max
        } else {
            fmax(va_max - cfg.decel * (t1 - cfg.period), 0.0)
        };
        let rate = (v1 + u_abs) * cfg.dt * (1.0 + 1e-9);
        let m = if rate > 0.0 {
            // (By the reciprocal, which does not wait for `free`.)
            let q = (free - slack) * (1.0 / rate) * (1.0 - 1e-12);
            // Non-negative, so truncation is floor.
            if q >= 1.0 {
                q.min(1e9) as i64 as usize
            } else {
                0
            }
        } else {
            steps // neither moves any more: every later step is this one's
        };
        j += 1 + m;
    }
    true
}

/// The fan's test at rest, `rest_box.distance_to_segment(a, b) - circ - thr >= slack`,
/// decided from the distance with [`norm`]s for libm's `hypot` where that is at least `slack`
/// from the test's edge (the two distances differ by an ulp or two of the coordinates, far
/// below `slack`: 1 nm and 1e-12 of them), else by the test itself. Its six `hypot`s were a
/// sixth of the fan's decision (`samples_20x20 safenav cruise`).
fn rest_keeps(rest_box: &Rect, (a, b): (Point2, Point2), circ: f64, thr: f64, slack: f64) -> bool {
    let room = square_segment_distance(rest_box, a, b) - circ - thr;
    if room >= 2.0 * slack {
        true
    } else if room < 0.0 {
        false
    } else {
        rest_box.distance_to_segment(a, b) - circ - thr >= slack
    }
}
