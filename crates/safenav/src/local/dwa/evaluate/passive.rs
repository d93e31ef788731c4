//! Passive safety of one DWA sample (Fraichard & Asama 2004, read for a braking robot): can the
//! robot, after holding the sample one control period, brake to rest along its arc and stay
//! there untouched by every tracked moving obstacle? A child of [`super`] for its scratch and
//! per-cycle constants.

use super::{EvalConfig, Sample, Scratch, StepLen, pose_point};
use crate::geometry::{Point2, norm};
use crate::local::obstacles::DynamicObstacle;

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
/// brakes) and rests where it stops for [`DwaParams::rest_horizon_s`]. True when no moving
/// obstacle, predicted with its velocity (and its turns, as mirror images), touches the disc
/// on the way or at rest. A stop beyond the predicted arc is taken at the arc's end.
pub(super) fn brakes_safely(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    v: f64,
) -> f64 {
    let n = cfg.steps;
    let unit = &sc.unit[..=n];
    let va = v.abs();
    let t_brake = va / cfg.decel;
    let t_stop = cfg.period + t_brake;
    let t_end = t_stop + cfg.rest_s;
    // Arc length driven by time t.
    let arc_at = |t: f64| {
        if t <= cfg.period {
            va * t
        } else {
            let tb = (t - cfg.period).min(t_brake);
            va * cfg.period + va * tb - 0.5 * cfg.decel * tb * tb
        }
    };
    // Position at arc length `a` along the sample's unit path (linear between its poses).
    let at_arc = |a: f64| {
        if s.len <= 0.0 {
            return cfg.start;
        }
        let kf = (a / s.len).min(n as f64);
        let k = (kf as usize).min(n.saturating_sub(1));
        let f = kf - k as f64;
        let (u0, u1) = (unit[k], unit[(k + 1).min(n)]);
        pose_point(
            cfg.start,
            s.step_m,
            Point2::new(u0.x + (u1.x - u0.x) * f, u0.y + (u1.y - u0.y) * f),
        )
    };
    let arc_total = arc_at(t_stop);
    let rest = at_arc(arc_total);
    // Bounded work for any input: a stop that takes longer than four horizons (an absurd control
    // period or speed) is checked over that long only, and then as if at rest.
    let max_steps = 4 * n.max(1);
    let moving_steps = ceil_steps(t_stop / cfg.dt, max_steps);
    let mut first = f64::INFINITY;
    for o in dynamic {
        let circ = o.shape.bounding_radius_m();
        let speed = norm(o.velocity_m_s.x, o.velocity_m_s.y);
        let gap = {
            let r = o.relative(cfg.start, 0.0);
            norm(r.x, r.y) - circ - s.thr
        };
        // Out of reach over the whole manoeuvre: the relative point moves at most this far.
        if gap > arc_total + speed * t_end {
            continue;
        }
        // Steps certified clear by a distance bound are skipped: the robot's point and the
        // obstacle (or the reach of a hypothetical turn) close in by at most this per step.
        let rel_step = StepLen::new((va + speed) * cfg.dt);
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
                t0 = (j as f64 * cfg.dt).min(t_stop);
                a0 = arc_at(t0);
                p0 = at_arc(a0);
                continue;
            }
            let t1 = ((j + 1) as f64 * cfg.dt).min(t_stop);
            let a1 = arc_at(t1);
            let p1 = at_arc(a1);
            if o.hypothetical {
                // It may turn back at any moment: by t1 it can be anywhere on `c ± u t1`.
                let r = o.relative(p1, 0.0);
                let (ux, uy) = (o.velocity_m_s.x * t1, o.velocity_m_s.y * t1);
                if o.shape.centred_segment_within(
                    Point2::new(r.x - ux, r.y - uy),
                    Point2::new(r.x + ux, r.y + uy),
                    s.thr,
                ) {
                    first = t0;
                    break;
                }
            } else if o.exists_during(t0, t1) {
                // The part of the step during which it exists (the robot's end points kept:
                // conservative for the short step).
                let (ta, tb) = (t0.max(o.appears_at_s), t1.min(o.vanishes_at_s));
                if o.shape
                    .centred_segment_within(o.relative(p0, ta), o.relative(p1, tb), s.thr)
                {
                    first = t0;
                    break;
                }
            }
            j += 1;
            t0 = t1;
            a0 = a1;
            p0 = p1;
        }
        // At rest: the obstacle sweeps past a fixed point (a hypothetical turn only asks that
        // the robot can stop before it).
        if first > t_stop && !o.hypothetical && o.exists_during(t_stop, t_end) {
            let (ta, tb) = (t_stop.max(o.appears_at_s), t_end.min(o.vanishes_at_s));
            if o.shape
                .centred_segment_within(o.relative(rest, ta), o.relative(rest, tb), s.thr)
            {
                // When: step through the rest (only for a sample that is hit at all).
                let mut t = ta;
                let mut left = max_steps;
                while t < tb && t < first && left > 0 {
                    left -= 1;
                    let t2 = (t + cfg.dt).min(tb);
                    if o.shape.centred_segment_within(
                        o.relative(rest, t),
                        o.relative(rest, t2),
                        s.thr,
                    ) {
                        first = first.min(t);
                        break;
                    }
                    t = t2;
                }
            }
        }
    }
    first
}
