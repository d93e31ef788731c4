//! Tracing one sample's trajectory against the obstacles: its first contact with a static
//! obstacle (bounds traced along the path, exact values where a bound cannot decide), its first
//! contact with a moving obstacle, and the paper's clearance term `D`. A child of [`super`] for
//! its scratch and per-cycle constants.

use super::chord::{CHORD_STEPS, chord_clear_steps, chords_may_pay};
use super::sweep::DynamicSweep;
use super::{EvalConfig, Known, Sample, Scratch, StepLen};
use crate::geometry::{Point2, norm};
use crate::local::dwa::index::StaticQuery;
use crate::local::dwa::params::ObstacleTerm;
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::DynamicObstacle;

/// The first prediction step (segment k to k + 1) by whose end `o` exists, or `None` when it
/// never does within the `n` steps (or dynamic obstacles are not predicted and it is a future
/// one: `times` are then all 0).
#[inline]
fn first_step_existing(o: &DynamicObstacle, times: &[f64], n: usize) -> Option<usize> {
    if o.appears_at_s <= 0.0 {
        return Some(0);
    }
    (0..n).find(|&k| times.get(k + 1).is_some_and(|&t| o.exists_at(t)))
}

/// The steps `[0, K)` that no sample of the current ω (unit path in `sc.unit`, `v dt` in
/// `[s_lo, s_hi]`) can touch a static obstacle on with a threshold up to `thr` (m): `K`, from
/// which every sample's static trace may start (it would find those steps clear; the samples of
/// an ω otherwise each re-traced the same free stretch before the obstacle ahead).
///
/// Pose k of a sample is `start + v dt U_k`, linear in `v`: within `R_k = |s_hi - s_lo| |U_k| /
/// 2` of the fan's middle pose `m_k`. An exact clearance `e` of `m_k` keeps every sample's path
/// at least `e - R_k - j len` clear over its next j steps (`len`: the longest step), so the
/// steps for which that stays above `thr` (with the cycle's slack for the rounding of the
/// positions) are certified and the fan trace jumps past them; it stops at the first pose
/// that certifies none.
pub(super) fn fan_clear_prefix(
    q: &StaticQuery<'_>,
    sc: &Scratch,
    cfg: &EvalConfig,
    s_lo: f64,
    s_hi: f64,
    thr: f64,
) -> usize {
    let n = cfg.steps;
    let Some(fan) = Fan::new(s_lo, s_hi) else {
        return 0; // turning on the spot: the trace decides at once
    };
    let slack = cfg.known_slack;
    let cap = thr + CERTIFY_STEPS_FAN * fan.len;
    let prefix = fan.clear_prefix(n, |k| {
        let u = sc.unit[k];
        let (e, r) = if k == 0 {
            (cfg.start_clearance, 0.0)
        } else {
            let r = fan.spread(u);
            (q.exact(fan.middle(cfg, u), cap + r), r)
        };
        e - r - thr - slack
    });
    prefix.min(n)
}

/// The samples of the current ω as one fan, `v dt` in `[s_lo, s_hi]`: pose k of each is
/// `start + v dt U_k`, linear in `v`, so within `R_k = |s_hi - s_lo| |U_k| / 2` of the middle
/// pose `m_k`, and its path over the next j steps within `R_k + j len` of it (`len`: the
/// longest step). A distance `e` of `m_k` from an obstacle thus keeps every sample's path at
/// least `e - R_k - j len` from it.
struct Fan {
    len: f64,
    steps: StepLen,
    s_mid: f64,
    half: f64,
}

impl Fan {
    /// `None` when no sample moves (turning on the spot).
    #[inline]
    fn new(s_lo: f64, s_hi: f64) -> Option<Self> {
        let len = fmax(s_lo.abs(), s_hi.abs());
        (len > 0.0).then(|| Self {
            len,
            steps: StepLen::new(len),
            s_mid: 0.5 * (s_lo + s_hi),
            half: 0.5 * (s_hi - s_lo).abs(),
        })
    }

    /// `R_k` at the unit path's pose `u` (m, with a hair for rounding).
    #[inline]
    fn spread(&self, u: Point2) -> f64 {
        self.half * norm(u.x, u.y) * (1.0 + 1e-9)
    }

    /// The middle pose `m_k` at the unit path's pose `u`.
    #[inline]
    fn middle(&self, cfg: &EvalConfig, u: Point2) -> Point2 {
        super::pose_point(cfg.start, self.s_mid, u)
    }

    /// From step 0, jumps the whole steps that `free(k)` (m: the room every sample keeps
    /// from pose k on, `e - R_k` less the threshold and the slack) certifies, while below
    /// `limit`: the first step whose pose certifies none (or `limit` and past it).
    #[inline]
    fn clear_prefix(&self, limit: usize, mut free: impl FnMut(usize) -> f64) -> usize {
        let mut k = 0;
        while k < limit {
            let skip = self.steps.within(free(k));
            if skip == 0 {
                break;
            }
            k += skip;
        }
        k
    }
}

/// Steps one exact clearance of the fan trace ([`fan_clear_prefix`]) may certify, as
/// [`super::CERTIFY_STEPS`] for a sample.
const CERTIFY_STEPS_FAN: f64 = 16.0;

/// With moving obstacles held where they are (not predicted: the paper profile), the steps
/// `[0, K)` on which no sample of the current ω (unit path in `sc.unit`, `v dt` in `[s_lo,
/// s_hi]`) can come within `thr` (m) of any of them: [`first_dynamic_contact`] answers a sample
/// whose static contact comes by `K` without its trace, which would find those steps clear (its
/// setup and one distance bound were a tenth of the paper profile's benchmark cycle, for
/// nothing: most trajectories meet the wall long before the obstacle).
///
/// The certificate is [`fan_clear_prefix`]'s, with the obstacle's shape for the static map: a
/// sample's pose k is within `R_k` of the fan's middle pose `m_k`, and its path over the next j
/// steps within `R_k + j len` of it, so the distance `e` of `m_k` from the shape keeps every
/// sample's path at least `e - R_k - j len` away; the steps for which that stays above `thr`
/// with a slack (1 nm and 1e-12 of the coordinates, far above their rounding) are certified, so
/// every exact test of them says "clear". Hypothetical obstacles are not traced (none here).
pub(super) fn held_clear_prefix(
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    (s_lo, s_hi): (f64, f64),
    thr: f64,
) -> usize {
    let n = cfg.steps;
    let Some(fan) = Fan::new(s_lo, s_hi) else {
        return 0; // turning on the spot: each trace decides at once
    };
    let unit = &sc.unit[..=n];
    let mut clear_to = n;
    for o in dynamic.iter().filter(|o| !o.hypothetical) {
        let scale = 1.0
            + cfg.start.x.abs()
            + cfg.start.y.abs()
            + o.position.x.abs()
            + o.position.y.abs()
            + fan.len * n as f64;
        let slack = 1e-9 + 1e-12 * scale;
        let prefix = fan.clear_prefix(clear_to, |k| {
            let u = unit[k];
            // Held: placed at time 0, as the trace places it.
            let e = o
                .shape
                .centred_distance_to_point_m(o.relative(fan.middle(cfg, u), 0.0));
            e - fan.spread(u) - thr - slack
        });
        clear_to = clear_to.min(prefix);
    }
    clear_to
}

/// The first step in `[from_step, to_step)` whose segment comes closer to a static obstacle
/// than the threshold, caching the exact values it computes in `sc.exact` (and in `sc.known`
/// for the samples after it).
///
/// Each step is decided as by the bare algorithm (bounds skip, then the exact values of its
/// ends, then the exact segment where the ends leave it open), except that a value an earlier
/// sample computed at its own pose k ([`Known`]: the previous v's of this ω, or this v's of the
/// previous ω) stands in for an exact query where its bounds, with their slack, decide the test
/// alone: the same test outcome, so the same contact step.
#[inline]
pub(super) fn first_static_contact(
    q: &StaticQuery<'_>,
    sc: &mut Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    (from_step, to_step): (usize, usize),
) -> Option<usize> {
    // An exact value already inside the threshold at the first step (the start, or where the
    // margin pass touched) is the contact, as the trace below finds (its bounds never exceed an
    // exact value): the common case at speed under the literal admissibility, answered without
    // the call.
    let to_step = to_step.min(cfg.steps);
    if from_step < to_step {
        let e = sc.exact[from_step];
        if e >= 0.0 && e < s.thr {
            return Some(from_step);
        }
    }
    // Chords only where the obstacle term does not read every pose's exact clearance anyway
    // (the paper's `D`) and a cell holds enough steps for one to pay; two builds of the trace,
    // so that the other keeps its loop as lean as it was (the chord's state cost the paper
    // profile's benchmark cycle 5% more instructions).
    // The known values' bound is a build of its own too (`BY_POSITION`, [`Known::bounds`]
    // against [`Known::bounds_same_omega`]): a branch in the loop cost every case 3-10%.
    let chords = cfg.obstacle_term == ObstacleTerm::ArcToContact && chords_may_pay(q, s);
    let steps = (from_step, to_step);
    match (chords, sc.known.per_v()) {
        (true, true) => trace_static_contact::<true, true>(q, sc, cfg, s, steps),
        (true, false) => trace_static_contact::<true, false>(q, sc, cfg, s, steps),
        (false, true) => trace_static_contact::<false, true>(q, sc, cfg, s, steps),
        (false, false) => trace_static_contact::<false, false>(q, sc, cfg, s, steps),
    }
}

/// The end of the steps on which the contact pass after the margin's looks for a contact of
/// the sample `s` of `(v, ω)`. When nothing but admissibility reads the contact
/// (`EvalConfig::contact_to_braking`, and no moving obstacle the ω can meet, which would be
/// traced up to it): the first step `K` whose start leaves room to brake
/// ([`EvalConfig::brakes_within`] of `K len`), from which on a contact no longer makes the
/// sample inadmissible. Otherwise, or when no step leaves room, the horizon. The traces past
/// `K` were a fifth of the heaviest cluttered-field cycles (a robot threading a gap enters its
/// margin early and meets its contact far ahead) and decided nothing.
#[inline(never)]
pub(super) fn contact_search_end(
    sc: &mut Scratch,
    cfg: &EvalConfig,
    dynamic: &[DynamicObstacle],
    s: &Sample,
    (v, w): (f64, f64),
) -> usize {
    let n = cfg.steps;
    if !cfg.contact_to_braking
        || !(dynamic.is_empty()
            || (cfg.predict_dynamic && DynamicSweep::clear_to_horizon(sc, cfg, dynamic)))
    {
        return n;
    }
    let stop_arc_m = cfg.stop_arc(v);
    let brakes = |k: usize| cfg.brakes_within(stop_arc_m, w, s.arc_m(k));
    // The test is monotone in the arc: the first step from the quotient, then moved to where
    // the test itself changes (the quotient's rounding); past the horizon, every step.
    let need_m = fmax(stop_arc_m, w * w / (2.0 * cfg.angular_decel));
    let q = need_m / s.len;
    // (NaN too: the step is 0.)
    if q.is_nan() || q > n as f64 {
        return if s.len == 0.0 && brakes(0) { 0 } else { n };
    }
    let mut k = q.ceil() as usize;
    while k > 0 && brakes(k - 1) {
        k -= 1;
    }
    while k < n && !brakes(k) {
        k += 1;
    }
    k
}

/// Whether lower bounds `e0`, `e1` of the static clearance at a step's two ends prove its
/// segment (the chord, no longer than `len`) at least `thr` clear, so that the exact segment
/// test would say the same.
///
/// The open discs of radius `e0` and `e1` around the ends hold no obstacle. Along the segment,
/// the clearance is at least `e0 - t` and `e1 - (len - t)` (1-Lipschitz), whose worst case is
/// `(e0 + e1 - len) / 2`; and at least the distance to the nearest point outside both discs,
/// which for a point of the segment is one of the discs' two crossing points: with both radii
/// cut to `m = min(e0, e1)`, at least `sqrt(m² - len² / 4)`. The second is the tight one where
/// the robot drives along an obstacle (both ends about `thr` clear: a few mm short of `thr`
/// instead of half a step), the first where one end is much clearer than the other.
#[inline]
pub(super) fn segment_certified(e0: f64, e1: f64, s: &Sample) -> bool {
    let m = fmin(e0, e1);
    0.5 * (e0 + e1 - s.len) >= s.thr || (m >= s.thr && m * m >= s.seg_thr2)
}

/// [`first_static_contact`] by tracing; `CHORDS`: runs of steps just clear of the threshold
/// are tried with one chord query ([`chord_clear_steps`]); `BY_POSITION`: the known values
/// come from other ω's ([`KnownRows::per_v`]) and bound by their true distance.
#[inline(never)]
fn trace_static_contact<const CHORDS: bool, const BY_POSITION: bool>(
    q: &StaticQuery<'_>,
    sc: &mut Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    (from_step, to_step): (usize, usize),
) -> Option<usize> {
    let n = cfg.steps;
    let (len, thr, cap) = (s.len, s.thr, s.cap);
    let unit = &sc.unit[..=n];
    let exact = &mut sc.exact[..=n];
    let known = &mut sc.known.current()[..=n];
    let chords = &mut sc.chords;
    // Chords are tried in runs of steps that each needed their end's value (threading a gap),
    // and after one fails, not again for as many steps.
    let mut stepped = false;
    let mut chord_from = 0;
    let pt = |k: usize| s.at(cfg, unit, k);
    let exact_at = |k: usize, exact: &mut [f64], known: &mut [Known]| {
        if exact[k] < 0.0 {
            let e = q.exact(pt(k), cap);
            exact[k] = e;
            known[k] = Known {
                value: e,
                at: pt(k),
                step_m: s.step_m,
                exact: e < cap,
            };
        }
        exact[k]
    };
    // (lower, upper) bounds of the clearance at pose k from a known value: by the true distance
    // where the values come from other ω's, else (the same ω's, pose k) by the step's change,
    // which needs no square root.
    let bounds = |k: usize, known: &[Known]| {
        if BY_POSITION {
            known[k].bounds(pt(k), cfg.known_slack)
        } else {
            known[k].bounds_same_omega(s.step_m, k, cfg.known_slack)
        }
    };
    // With the bound by position, the bounds at pose k + 1 of a step taken are kept for the
    // next iteration's pose k: the same value and position, unless an exact value was computed
    // there after them (one bound a step, where each pose's took two: the position bound's
    // square root is on this loop's critical path; the step bound is cheaper than the keeping,
    // so it is recomputed).
    let mut next_bounds: Option<(f64, f64)> = None;
    // (Bounded by the horizon here, so that the loop's indexing needs no checks.)
    let to_step = to_step.min(n);
    let mut k = from_step;
    while k < to_step {
        let after_step = stepped;
        stepped = false;
        let (lo0, hi0) = match next_bounds.take() {
            Some(b) => b,
            None => bounds(k, known),
        };
        // A value known here (from this sample or an earlier one, [`Known`]) may skip on its
        // own,
        // without the cell bound.
        let skip = s.steps.within(fmax(exact[k], lo0) - thr);
        if skip > 0 {
            k += skip;
            continue;
        }
        // The cell bound never exceeds the clearance, which a known value bounds by `hi0`:
        // below one step past the threshold it cannot skip, so its square root (on this loop's
        // critical path) is left out; the tests below decide as they would with it. Nor is it
        // taken where the cell bound falls short of that step
        // (`StaticQuery::lower_bound_reaching`): only `bound >= thr + len` (a skip) and,
        // turning on the spot, `bound >= thr` read it.
        let known_bound = fmax(exact[k], lo0);
        let bound = if hi0 < thr + len || known[k].within_step(thr + len) {
            known_bound
        } else {
            // Out of line with the per-ω rows (a robot at speed, whose previous v decides
            // most steps near the contact: one iteration in seven asks, `samples_20x20`), so
            // that the trace does not load and keep the map's geometry for it on every call
            // (1-1.4% of those cycles); inline with the per-v rows, which ask often (a slow
            // robot threading a gap).
            fmax(
                known_bound,
                if BY_POSITION {
                    q.lower_bound_reaching(pt(k), thr + len)
                } else {
                    q.lower_bound_reaching_cold(pt(k), thr + len)
                },
            )
        };
        let skip = s.steps.within(bound - thr);
        if skip > 0 {
            // Kept for the samples after this one (a lower bound only), unless an exact value
            // is known here.
            if !known[k].exact {
                known[k] = Known {
                    value: bound,
                    at: pt(k),
                    step_m: s.step_m,
                    exact: false,
                };
            }
            k += skip;
            continue;
        }
        if len == 0.0 && bound >= thr {
            return None; // the robot turns on the spot: the footprint does not change
        }
        let e0 = if hi0 < thr {
            return Some(k);
        } else if lo0 >= thr {
            lo0
        } else {
            let e0 = exact_at(k, exact, known);
            if e0 < thr {
                return Some(k);
            }
            let skip = s.steps.within(e0 - thr);
            if skip > 0 {
                k += skip;
                continue;
            }
            e0
        };
        if len == 0.0 {
            return None;
        }
        if CHORDS && after_step && k >= chord_from {
            let m = chord_clear_steps(q, chords, unit, known, cfg, s, k, (exact[k], exact[k - 1]));
            if m > 0 {
                k += m;
                continue;
            }
            chord_from = k + CHORD_STEPS;
        }
        let (lo1, hi1) = bounds(k + 1, known);
        let unknown1 = exact[k + 1] < 0.0;
        if hi1 < thr {
            return Some(k);
        }
        let e1 = if lo1 >= thr {
            lo1
        } else {
            let e1 = exact_at(k + 1, exact, known);
            if e1 < thr {
                return Some(k);
            }
            e1
        };
        // The ends' bounds certify the segment, else the test with their exact values.
        if !segment_certified(e0, e1, s) {
            let e0 = exact_at(k, exact, known);
            let e1 = exact_at(k + 1, exact, known);
            if !segment_certified(e0, e1, s) && q.segment_exact(pt(k), pt(k + 1), thr) < thr {
                return Some(k);
            }
        }
        if BY_POSITION && !(unknown1 && exact[k + 1] >= 0.0) {
            next_bounds = Some((lo1, hi1));
        }
        stepped = true;
        k += 1;
    }
    None
}

/// The first contact with a moving obstacle before `static_contact` (one obstacle at a time,
/// each only on the steps before the contact found so far): the first contact overall and
/// whether it is dynamic. The point relative to an obstacle moves at most `len + |u| dt` per
/// step, so a distance bound skips the steps it certifies; with obstacles predicted to move,
/// only the steps the ω's broad phase ([`DynamicSweep`]) leaves open are tested instead.
#[inline]
pub(super) fn first_dynamic_contact(
    dynamic: &[DynamicObstacle],
    sc: &mut Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    static_contact: Option<usize>,
) -> (Option<usize>, bool) {
    // The ω's broad phase cleared every step before the limit for every obstacle (or there is
    // none): the common case, answered without the trace's setup.
    let limit = static_contact.unwrap_or(cfg.steps);
    if dynamic.is_empty()
        || if cfg.predict_dynamic {
            sc.sweep.all_clear_before(limit)
        } else {
            limit <= sc.held_clear_to
        }
    {
        return (static_contact, false);
    }
    // One call site for both traces: two, in this function inlined into the sample's
    // evaluation, changed that code's registers for every cycle (clutter, which never traces
    // a moving obstacle, took 0.3% more instructions).
    let trace = if cfg.predict_dynamic {
        trace_swept_contact
    } else {
        trace_held_contact
    };
    trace(dynamic, sc, cfg, s, static_contact)
}

/// [`first_dynamic_contact`] by tracing, with obstacles predicted to move: only the steps the
/// ω's broad phase leaves open are tested (the others are clear for every sample of this ω:
/// the exact test of each would say so). The relative point then moves `len + |u| dt` per
/// step, so bounds skipped little, and near the obstacle every step was tested.
#[inline(never)]
fn trace_swept_contact(
    dynamic: &[DynamicObstacle],
    sc: &mut Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    static_contact: Option<usize>,
) -> (Option<usize>, bool) {
    let n = cfg.steps;
    let mut contact = static_contact;
    let mut limit = contact.unwrap_or(n);
    let mut dynamic_contact = false;
    if limit == 0 {
        return (contact, false); // a static contact at the start: no step left to test
    }
    for (i, o) in dynamic.iter().enumerate().filter(|(_, o)| !o.hypothetical) {
        // Every step before the limit already cleared for this ω: nothing to test.
        if sc.sweep.clear_before(i, limit) {
            continue;
        }
        // A predicted future obstacle counts from the step during which it appears; the scan
        // starts past the steps already found clear for this ω.
        let Some(mut k) = first_step_existing(o, &sc.times, n) else {
            continue;
        };
        k = k.max(sc.sweep.clear_to(i));
        // The relative point at the end of the last step tested (`(step, point)`): the start
        // of the next step when that one is open too, the same expression, so the same bits.
        let mut end_point = (usize::MAX, Point2::default());
        'scan: while k < limit {
            let Some((base, mut bits, end)) = DynamicSweep::open_steps(sc, cfg, i, o, k, limit)
            else {
                break;
            };
            let (unit, times) = (&sc.unit[..=n], &sc.times[..=n]);
            while bits != 0 {
                let j = base + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if times[j] >= o.vanishes_at_s {
                    break 'scan; // turned back: its mirror image goes on
                }
                let ra = if end_point.0 == j {
                    end_point.1
                } else {
                    o.relative(s.at(cfg, unit, j), times[j])
                };
                let rb = o.relative(s.at(cfg, unit, j + 1), times[j + 1]);
                if o.shape.centred_segment_within(ra, rb, s.thr) {
                    contact = Some(j);
                    limit = j;
                    dynamic_contact = true;
                    break 'scan;
                }
                end_point = (j + 1, rb);
            }
            k = end;
        }
    }
    (contact, dynamic_contact)
}

/// [`first_dynamic_contact`] by tracing, with obstacles held where they are (the paper
/// profile): a distance bound skips to the first step near it, in about one skip, cheaper than
/// the broad phase (`dwa_loop` user time).
#[inline(never)]
fn trace_held_contact(
    dynamic: &[DynamicObstacle],
    sc: &mut Scratch,
    cfg: &EvalConfig,
    s: &Sample,
    static_contact: Option<usize>,
) -> (Option<usize>, bool) {
    let n = cfg.steps;
    let mut contact = static_contact;
    let mut limit = contact.unwrap_or(n);
    let mut dynamic_contact = false;
    if limit == 0 {
        return (contact, false); // a static contact at the start: no step left to test
    }
    // Held obstacles do not move: the relative point moves by the sample's own step, whose
    // reciprocal the sample already has (a division per sample and obstacle was on this
    // trace's critical path).
    debug_assert!(!cfg.predict_dynamic);
    let rel_step = s.steps;
    for o in dynamic.iter().filter(|o| !o.hypothetical) {
        let circ = o.shape.bounding_radius_m();
        // A predicted future obstacle counts from the step during which it appears.
        let Some(mut k) = first_step_existing(o, &sc.times, n) else {
            continue;
        };
        while k < limit {
            let (unit, times) = (&sc.unit[..=n], &sc.times);
            if times[k] >= o.vanishes_at_s {
                break; // turned back: its mirror image goes on
            }
            let ra = o.relative(s.at(cfg, unit, k), times[k]);
            let bound = norm(ra.x, ra.y) - circ;
            let skip = rel_step.within(bound - s.thr);
            if skip > 0 {
                k += skip;
                continue;
            }
            let rb = o.relative(s.at(cfg, unit, k + 1), times[k + 1]);
            if o.shape.centred_segment_within(ra, rb, s.thr) {
                contact = Some(k);
                limit = k;
                dynamic_contact = true;
                break;
            }
            k += 1;
        }
    }
    (contact, dynamic_contact)
}

/// How far the robot's position relative to `o` can move in one step (m).
#[inline]
fn relative_step(cfg: &EvalConfig, o: &DynamicObstacle, len: f64) -> f64 {
    len + if cfg.predict_dynamic {
        norm(o.velocity_m_s.x, o.velocity_m_s.y) * cfg.dt
    } else {
        0.0
    }
}

/// `D` of [`ObstacleTerm::Clearance`] for a trajectory without contact: the smallest clearance
/// from the robot's surface over the predicted positions, capped at `D_max`, reusing the exact
/// static values [`first_static_contact`] cached. The start is one of the positions, so its
/// clearance bounds the minimum from the outset.
pub(super) fn clearance_term(
    q: &StaticQuery<'_>,
    dynamic: &[DynamicObstacle],
    sc: &Scratch,
    cfg: &EvalConfig,
    s: &Sample,
) -> f64 {
    let n = cfg.steps;
    let (unit, times, exact) = (&sc.unit[..=n], &sc.times, &sc.exact);
    let pt = |k: usize| s.at(cfg, unit, k);
    let mut best = fmin(cfg.obstacle_cap + cfg.radius, cfg.start_clearance);
    for o in dynamic.iter().filter(|o| !o.hypothetical) {
        let rel_step = StepLen::new(relative_step(cfg, o, s.len));
        let circ = o.shape.bounding_radius_m();
        let mut k = match first_step_existing(o, times, n) {
            Some(k) => k + usize::from(!o.exists_at(times[k])),
            None => continue,
        };
        while k <= n {
            if times[k] >= o.vanishes_at_s {
                break;
            }
            let rel = o.relative(pt(k), times[k]);
            let bound = norm(rel.x, rel.y) - circ;
            if bound >= best {
                if rel_step.m == 0.0 {
                    break;
                }
                k += rel_step.within(bound - best) + 1;
                continue;
            }
            best = fmin(best, o.shape.centred_distance_to_point_m(rel));
            k += 1;
        }
    }
    if s.len > 0.0 {
        let mut k = 1;
        while k <= n {
            // A cached value is usable when exact (below its cap) or capped above best.
            let cached = exact[k];
            let usable = cached >= 0.0 && (cached < s.cap || s.cap >= best);
            // Only `bound >= best` reads the cell bound: its root is taken only where it may.
            let bound = if usable {
                cached
            } else {
                fmax(cached, q.lower_bound_reaching(pt(k), best))
            };
            if bound >= best {
                k += s.steps.within(bound - best) + 1;
                continue;
            }
            best = if usable {
                cached
            } else {
                fmin(best, q.exact(pt(k), best))
            };
            k += 1;
        }
    }
    (best - cfg.radius).clamp(0.0, cfg.obstacle_cap)
}
