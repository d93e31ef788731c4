//! Passive safety of one DWA sample (Fraichard & Asama 2004, read for a braking robot): can the
//! robot, after holding the sample one control period, brake to rest along its arc and stay
//! there untouched by every tracked moving obstacle? A child of [`super`] for its scratch and
//! per-cycle constants; the per-ω part ([`PassiveFan`]) in [`fan`].

use super::{EvalConfig, Sample, Scratch, StepLen, pose_point};
use crate::geometry::{Point2, norm};
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::DynamicObstacle;
use crate::shape::ObstacleShape;

mod fan;
pub(super) use fan::PassiveFan;

/// `(min, max)` of `|v|` over the samples of one ω, whose `v` spans `[v_lo, v_hi]`.
fn abs_speed_range(v_lo: f64, v_hi: f64) -> (f64, f64) {
    let va_max = fmax(v_lo.abs(), v_hi.abs());
    let va_min = if v_lo <= 0.0 && v_hi >= 0.0 {
        0.0
    } else {
        fmin(v_lo.abs(), v_hi.abs())
    };
    (va_min, va_max)
}

/// `(x.ceil().min(max as f64)) as usize`, without the libm call that `ceil` is on x86-64
/// without SSE4.1 for the usual `0 <= x < 9e15` (an exact integer then); the same value.
#[inline]
fn ceil_steps(x: f64, max: usize) -> usize {
    if (0.0..9.0e15).contains(&x) {
        let t = x as u64;
        let c = if (t as f64) < x { t + 1 } else { t };
        usize::try_from(c).map_or(max, |c| c.min(max))
    } else {
        (x.ceil().min(max as f64)) as usize
    }
}

/// Passive safety against the moving obstacles (Fraichard & Asama's inevitable collision
/// states, read for a braking robot): the command `(v, ω)` is held one control period, then the
/// robot brakes at `v̇_b` along the same arc (the curvature kept, as the no-admissible fallback
/// brakes) and rests where it stops for [`crate::DwaParams::rest_horizon_s`]. True when no moving
/// obstacle, predicted with its velocity (and its turns, as mirror images), touches the disc
/// on the way or at rest. A stop beyond the predicted arc is taken at the arc's end.
pub(super) fn brakes_safely(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    v: f64,
) -> f64 {
    if sc.passive_fan.all {
        return f64::INFINITY;
    }
    brakes_safely_after(dynamic, sc, cfg, s, v, Some(&sc.passive_fan))
}

/// A blind bet ([`DwaParams::brake_before_blind_bets`](crate::DwaParams::brake_before_blind_bets)):
/// braking from the sample now first meets a moving obstacle at `contact_s`, before the robot
/// is at rest, and holding it longer and braking then is not safe either, for any hold of 2,
/// 4, 8, ... control periods whose braked stop lies within the predicted arc (beyond it the
/// path is not known). A bet with such an exit (a crossing ahead of an obstacle, braking once
/// past its lane) keeps its rank; one without commits the robot to a race it can only lose by
/// driving into the obstacle.
pub(super) fn is_blind_bet(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    v: f64,
    contact_s: f64,
) -> bool {
    let va = v.abs();
    if va <= 0.0 || contact_s >= cfg.period + va / cfg.decel {
        return false;
    }
    // Arc length the held trajectory covers (to the unit path's last pose).
    let arc_held = s.len * cfg.steps as f64;
    let brake_arc = va * va / (2.0 * cfg.decel);
    let mut hold = 2.0 * cfg.period;
    while va * hold + brake_arc <= arc_held {
        let later = EvalConfig {
            period: hold,
            ..*cfg
        };
        // The per-ω fan was decided for one period's hold: no obstacle is skipped here.
        if brakes_safely_after(dynamic, sc, &later, s, v, None) == f64::INFINITY {
            return false;
        }
        hold *= 2.0;
    }
    true
}

/// One sample's braking manoeuvre after a hold of `cfg.period`: when it stops, where it is on
/// the way and at rest.
struct Braking<'a> {
    cfg: &'a EvalConfig,
    s: &'a Sample,
    unit: &'a [Point2],
    n: usize,
    t_brake: f64,
    t_stop: f64,
    t_end: f64,
    /// The arc driven by `t_stop`.
    arc_total: f64,
    /// Where the robot rests.
    rest: Point2,
    va: f64,
}

impl<'a> Braking<'a> {
    #[inline]
    fn new(cfg: &'a EvalConfig, s: &'a Sample, unit: &'a [Point2], v: f64) -> Self {
        let va = v.abs();
        let t_brake = va / cfg.decel;
        let t_stop = cfg.period + t_brake;
        let mut b = Self {
            cfg,
            s,
            unit,
            n: cfg.steps,
            t_brake,
            t_stop,
            t_end: t_stop + cfg.rest_s,
            arc_total: 0.0,
            rest: cfg.start,
            va,
        };
        b.arc_total = b.arc_at(t_stop);
        b.rest = b.at_arc(b.arc_total);
        b
    }

    /// Arc length driven by time t.
    #[inline]
    fn arc_at(&self, t: f64) -> f64 {
        let (cfg, va) = (self.cfg, self.va);
        if t <= cfg.period {
            va * t
        } else {
            // (`fmin`: `f64::min` without its NaN test, the same value for these numbers.)
            let tb = fmin(t - cfg.period, self.t_brake);
            va * cfg.period + va * tb - 0.5 * cfg.decel * tb * tb
        }
    }

    /// Position at arc length `a` along the sample's unit path (linear between its poses).
    #[inline]
    fn at_arc(&self, a: f64) -> Point2 {
        let (s, n, unit) = (self.s, self.n, self.unit);
        if s.len <= 0.0 {
            return self.cfg.start;
        }
        let kf = fmin(a / s.len, n as f64);
        // In `[0, n]`: through i64, one conversion instruction, the same index.
        let k = (kf as i64 as usize).min(n.saturating_sub(1));
        let f = kf - k as f64;
        let (u0, u1) = (unit[k], unit[(k + 1).min(n)]);
        pose_point(
            self.cfg.start,
            s.step_m,
            Point2::new(u0.x + (u1.x - u0.x) * f, u0.y + (u1.y - u0.y) * f),
        )
    }

    /// Bounded work for any input: a stop that takes longer than four horizons (an absurd
    /// control period or speed) is checked over that long only, and then as if at rest.
    #[inline]
    fn max_steps(&self) -> usize {
        4 * self.n.max(1)
    }
}

/// [`brakes_safely`] with the hold `cfg.period`, with what the per-ω `fan` decided (only for
/// the one-period hold it was decided for).
///
/// The common case (the fan cleared the braking motion, the obstacle is not a hypothetical
/// turn, the rest is clear) runs here; the step-by-step traces are apart
/// ([`braking_contact`], [`turn_back_at_rest`], [`rest_contact`]), so that their registers
/// do not spill around that path (a third of this function's instructions).
fn brakes_safely_after(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    v: f64,
    fan: Option<&PassiveFan>,
) -> f64 {
    let unit = &sc.unit[..=cfg.steps];
    let b = Braking::new(cfg, s, unit, v);
    let (t_stop, t_end) = (b.t_stop, b.t_end);
    let mut first = f64::INFINITY;
    // With the per-ω fan (the one-period hold it was decided for): the obstacles it skips, and
    // those whose braking motion its step boxes cleared.
    let skipped = |i: usize| fan.is_some_and(|f| f.clear.get(i).copied().unwrap_or(false));
    let braked_clear = |i: usize| fan.is_some_and(|f| f.moving.get(i).copied().unwrap_or(false));
    for (i, o) in dynamic.iter().enumerate().filter(|(i, _)| !skipped(*i)) {
        let braking_clear = braked_clear(i);
        let circ = o.shape.bounding_radius_m();
        let speed = norm(o.velocity_m_s.x, o.velocity_m_s.y);
        let gap = {
            let r = o.relative(cfg.start, 0.0);
            norm(r.x, r.y) - circ - s.thr
        };
        // Out of reach over the whole manoeuvre: the relative point moves at most this far.
        if gap > b.arc_total + speed * t_end {
            continue;
        }
        // The ω's step boxes cleared the whole braking motion: only the rest is left.
        if !braking_clear {
            first = braking_contact(&b, o, circ, speed, first);
        }
        if first > t_stop && o.hypothetical {
            first = fmin(first, turn_back_at_rest(&b, o));
        }
        // At rest: the obstacle sweeps past a fixed point.
        if first > t_stop && !o.hypothetical && o.exists_during(t_stop, t_end) {
            let (ta, tb) = (fmax(t_stop, o.appears_at_s), fmin(t_end, o.vanishes_at_s));
            let rest = b.rest;
            if o.shape
                .centred_segment_within(o.relative(rest, ta), o.relative(rest, tb), s.thr)
            {
                first = rest_contact(&b, o, (ta, tb), first);
            }
        }
    }
    first
}

/// The first step of `b`'s braking motion (its start time) on which `o` comes within the
/// sample's threshold, or `first` when none before it does.
#[inline(never)]
fn braking_contact(b: &Braking<'_>, o: &DynamicObstacle, circ: f64, speed: f64, first: f64) -> f64 {
    let (cfg, s) = (b.cfg, b.s);
    let t_stop = b.t_stop;
    let arc_total = b.arc_total;
    let moving_steps = ceil_steps(t_stop / cfg.dt, b.max_steps());
    // Steps certified clear by a distance bound are skipped: the robot's point and the
    // obstacle (or the reach of a hypothetical turn) close in by at most this per step.
    let rel_step = StepLen::new((b.va + speed) * cfg.dt);
    // Near the stop the robot has little arc left: a bound beyond that arc certifies the
    // steps the obstacle alone needs to close the rest (braking, the robot slows down
    // while `rel_step` assumes its full speed: skips by it alone shrink toward the stop).
    let obstacle_step = StepLen::new(speed * cfg.dt);
    let mut j = 0usize;
    let mut t0 = 0.0_f64;
    let mut a0 = 0.0_f64;
    let mut p0 = cfg.start;
    while j < moving_steps {
        if t0 >= first {
            break;
        }
        let c0 = if o.hypothetical {
            o.position
        } else {
            o.position_at(t0)
        };
        let reach = if o.hypothetical { speed * t0 } else { 0.0 };
        let bound = norm(p0.x - c0.x, p0.y - c0.y) - circ - s.thr - reach;
        // (A bound barely above one step may certify none: rounding; then step normally.)
        // The robot moves at most `arc_total - a0` more (the path is 1-Lipschitz in arc
        // length; 1 nm and more of slack for the rounding of the arc lengths).
        let beyond_arc = bound - (arc_total - a0) - cfg.known_slack;
        let skip = if beyond_arc >= 0.0 && obstacle_step.m == 0.0 {
            moving_steps
        } else {
            rel_step.within(bound).max(obstacle_step.within(beyond_arc))
        };
        if skip > 0 {
            j = j.saturating_add(skip).min(moving_steps);
            if j == moving_steps {
                break; // the whole motion is clear: no next step to place
            }
            t0 = fmin(j as f64 * cfg.dt, t_stop);
            a0 = b.arc_at(t0);
            p0 = b.at_arc(a0);
            continue;
        }
        let t1 = fmin((j + 1) as f64 * cfg.dt, t_stop);
        let a1 = b.arc_at(t1);
        let p1 = b.at_arc(a1);
        if o.hypothetical {
            // It may turn back at any moment: by t1 it can be anywhere on `c ± u t1`, and
            // the robot anywhere on its step.
            let w = Point2::new(o.velocity_m_s.x * t1, o.velocity_m_s.y * t1);
            if step_meets_turn_back(o.shape, o.relative(p0, 0.0), o.relative(p1, 0.0), w, s.thr) {
                return t0;
            }
        } else if o.exists_during(t0, t1) {
            // The part of the step during which it exists (the robot's end points kept:
            // conservative for the short step).
            let (ta, tb) = (fmax(t0, o.appears_at_s), fmin(t1, o.vanishes_at_s));
            if o.shape
                .centred_segment_within(o.relative(p0, ta), o.relative(p1, tb), s.thr)
            {
                return t0;
            }
        }
        j += 1;
        t0 = t1;
        a0 = a1;
        p0 = p1;
    }
    first
}

/// At rest, a hypothetical turn: by t the obstacle may be anywhere on `c ± u t`, a segment
/// that only grows; the first step of the rest it reaches the robot at (infinite: none).
#[inline(never)]
fn turn_back_at_rest(b: &Braking<'_>, o: &DynamicObstacle) -> f64 {
    let r = o.relative(b.rest, 0.0);
    let reaches = |t: f64| {
        let (ux, uy) = (o.velocity_m_s.x * t, o.velocity_m_s.y * t);
        o.shape.centred_segment_within(
            Point2::new(r.x - ux, r.y - uy),
            Point2::new(r.x + ux, r.y + uy),
            b.s.thr,
        )
    };
    if !reaches(b.t_end) {
        return f64::INFINITY;
    }
    let mut t = b.t_stop;
    let mut left = b.max_steps();
    while t < b.t_end && left > 0 && !reaches(t) {
        left -= 1;
        t = fmin(t + b.cfg.dt, b.t_end);
    }
    t
}

/// When a robot resting at `b.rest` is met by `o` during `[ta, tb]` (where it is met at all):
/// the start of the first step of the rest that meets it, or `first` when none before it
/// does.
///
/// Steps certified clear by a distance bound are not tested: from a step's start `t` the
/// obstacle's centre moves `|u|` a second, so its relative segment over every later step
/// ending by `t + k dt` stays within `|u| k dt` of the point at `t`, and the test of each says
/// "clear" while the point's distance to the shape (1-Lipschitz) less that keeps `thr` (and
/// `slack` for the rounding of the positions and of the times' sums). The loop and its times
/// are the same.
#[inline(never)]
fn rest_contact(b: &Braking<'_>, o: &DynamicObstacle, (ta, tb): (f64, f64), first: f64) -> f64 {
    let rest = b.rest;
    let speed = norm(o.velocity_m_s.x, o.velocity_m_s.y);
    let slack = 1e-9
        + 1e-12
            * (rest.x.abs() + rest.y.abs() + o.position.x.abs() + o.position.y.abs() + speed * tb);
    let obstacle_step = StepLen::new(speed * b.cfg.dt * (1.0 + 1e-9));
    // Steps from the current one on that the last bound certified.
    let mut certified = 0usize;
    let mut t = ta;
    let mut left = b.max_steps();
    while t < tb && t < first && left > 0 {
        left -= 1;
        let t2 = fmin(t + b.cfg.dt, tb);
        if certified == 0 {
            let r = o.relative(rest, t);
            let free = o.shape.centred_distance_to_point_m(r) - b.s.thr - slack;
            certified = if obstacle_step.m > 0.0 {
                obstacle_step.within(free)
            } else if free >= 0.0 {
                usize::MAX // it does not move: clear for good
            } else {
                0
            };
        }
        if certified > 0 {
            certified -= 1;
        } else if o
            .shape
            .centred_segment_within(o.relative(rest, t), o.relative(rest, t2), b.s.thr)
        {
            return fmin(first, t);
        }
        t = t2;
    }
    first
}

/// Whether the sample held over the horizon may meet a moving obstacle whose end of sweep
/// ahead was never seen, should it turn back at any moment ([`DynamicObstacle::hypothetical`]:
/// by time `t` it may be anywhere on `c ± u t`), at any pose of the trajectory. The trajectory
/// is admissible against the obstacle's predicted motion; this asks whether it stays so if the
/// obstacle turns early.
pub(super) fn held_meets_turn_back(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
) -> bool {
    let n = cfg.steps;
    let unit = &sc.unit[..=n];
    dynamic.iter().filter(|o| o.hypothetical).any(|o| {
        (1..=n).any(|k| {
            let t = sc.times[k];
            let r = o.relative(s.at(cfg, unit, k), 0.0);
            let (ux, uy) = (o.velocity_m_s.x * t, o.velocity_m_s.y * t);
            o.shape.centred_segment_within(
                Point2::new(r.x - ux, r.y - uy),
                Point2::new(r.x + ux, r.y + uy),
                s.thr,
            )
        })
    })
}

/// Whether a robot stepping from `r0` to `r1` (relative to an obstacle's centre now) comes
/// within `thr` of the obstacle's `shape` anywhere the obstacle may be by the step's end, its
/// centre on `± w` (a turn back at any moment sweeps no further). The relative positions
/// `r0 + a (r1 - r0) - l w`, `a` in [0, 1], `l` in [-1, 1], fill a parallelogram: within when
/// one of its four edges is, or it holds the centre. Checking the step's end alone, as before,
/// missed contacts of up to half a step's travel.
fn step_meets_turn_back(shape: ObstacleShape, r0: Point2, r1: Point2, w: Point2, thr: f64) -> bool {
    let at = |r: Point2, l: f64| Point2::new(r.x + l * w.x, r.y + l * w.y);
    if shape.centred_segment_within(at(r1, -1.0), at(r1, 1.0), thr)
        || shape.centred_segment_within(at(r0, -1.0), at(r0, 1.0), thr)
        || shape.centred_segment_within(at(r0, -1.0), at(r1, -1.0), thr)
        || shape.centred_segment_within(at(r0, 1.0), at(r1, 1.0), thr)
    {
        return true;
    }
    // Inside: 0 = r0 + a d - l w for the step d (Cramer's rule; a degenerate parallelogram is
    // its edges).
    let d = Point2::new(r1.x - r0.x, r1.y - r0.y);
    let det = -d.x * w.y + w.x * d.y;
    if det == 0.0 || !det.is_finite() {
        return false;
    }
    let a = (r0.x * w.y - w.x * r0.y) / det;
    let l = (r0.x * d.y - d.x * r0.y) / det;
    (0.0..=1.0).contains(&a) && (-1.0..=1.0).contains(&l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_back_is_met_anywhere_on_the_step_not_only_at_its_end() {
        let disc = ObstacleShape::Disc { radius_m: 0.1 };
        let (thr, still) = (0.1, Point2::new(0.0, 0.0));
        // Passing 0.15 m from an obstacle that stays put: both ends of the step are 1 m away,
        // its middle 0.05 m from the disc.
        let (r0, r1) = (Point2::new(-1.0, 0.15), Point2::new(1.0, 0.15));
        assert!(step_meets_turn_back(disc, r0, r1, still, thr));
        assert!(
            !disc.centred_segment_within(r1, r1, thr),
            "the old end-only test"
        );
        // 0.25 m off: clear (0.15 from the disc).
        let (r0, r1) = (Point2::new(-1.0, 0.25), Point2::new(1.0, 0.25));
        assert!(!step_meets_turn_back(disc, r0, r1, still, thr));
        // The obstacle may have come up to 0.3 m along y by the step's end: met.
        assert!(step_meets_turn_back(
            disc,
            r0,
            r1,
            Point2::new(0.0, 0.3),
            thr
        ));
        // A parallelogram that holds the centre, its edges all far from it: met.
        let (r0, r1) = (Point2::new(-2.0, 0.0), Point2::new(2.0, 0.0));
        assert!(step_meets_turn_back(
            disc,
            Point2::new(r0.x, r0.y + 1.0),
            Point2::new(r1.x, r1.y + 1.0),
            Point2::new(0.0, 2.0),
            thr
        ));
    }
}
