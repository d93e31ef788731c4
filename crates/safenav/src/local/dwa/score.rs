//! The DWA's evaluation (eqs 13-16, 21): raw terms of a sample, normalisation across the
//! admissible set (section 3.1's methods I and II), the choice with its deterministic tie-break,
//! evasion, and the no-admissible fallback.

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, wrap_angle};
use crate::local::dwa::params::Weights;
use crate::local::robot::{RobotState, VelocityWindow};

/// Normalisation method I (section 3.1, for "larger is better" terms): `x / Σx`, or 0 when
/// `Σx = 0`.
pub fn normalise_method_i(value: f64, sum: f64) -> f64 {
    if sum > 0.0 { value / sum } else { 0.0 }
}

/// Normalisation method II (section 3.1, for "smaller is better" terms): `1 - x / Σx`, or 0 when
/// `Σx = 0`.
pub fn normalise_method_ii(value: f64, sum: f64) -> f64 {
    if sum > 0.0 { 1.0 - value / sum } else { 0.0 }
}

/// The four evaluation terms of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ScoreTerms {
    /// Heading H (raw: rad in `[0, π]`; computed for the scored class only, see
    /// [`SampleEvaluation::scores`]).
    pub heading: f64,
    /// Velocity S (raw: `|v|`, m/s).
    pub velocity: f64,
    /// Obstacle D (raw: m in `[0, D_max]`).
    pub obstacle: f64,
    /// Global path G' (raw: the caller's `F(p_end)`; 0 without a global cost).
    pub global: f64,
}

/// A sample's raw and normalised terms and its evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SampleScores {
    /// The terms before normalisation.
    pub raw: ScoreTerms,
    /// The terms after normalisation across the admissible set (H, S, D method I, G' method II;
    /// 0 for a term whose sum is 0, and for G' without a global cost).
    pub normalised: ScoreTerms,
    /// `α H + β S + γ D (+ η G')` of the normalised terms.
    pub total: f64,
}

/// One evaluated velocity sample of the last cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleEvaluation {
    /// Linear velocity (m/s).
    pub v_m_s: f64,
    /// Angular velocity (rad/s).
    pub omega_rad_s: f64,
    /// In `V_b` (eq 11-12, as the admissibility switch reads it).
    pub admissible: bool,
    /// Keeps the clearance margin ([`DwaParams::keep_margin`](crate::DwaParams::keep_margin));
    /// true when no margin is kept.
    pub keeps_margin: bool,
    /// The arc length (m) the sample drives before its footprint comes within the margin of an
    /// obstacle, capped at `D_max` (`D_max` when it never does within the horizon).
    pub margin_free_arc_m: f64,
    /// The robot can brake to rest from it and stay there untouched by the moving obstacles
    /// ([`DwaParams::passive_safety`](crate::DwaParams::passive_safety)); true when not checked.
    pub passive_safe: bool,
    /// When braking from it to rest first meets a moving obstacle (s from now; infinite when
    /// passively safe or not checked).
    pub passive_contact_s: f64,
    /// Held over the horizon, it may meet a moving obstacle that turns back before the end of
    /// its sweep was seen (a hypothetical turn, [`crate::DynamicObstacle::hypothetical`]);
    /// checked only for admissible samples that are not passively safe, false otherwise.
    #[serde(default)]
    pub meets_turn_back: bool,
    /// Braking from it now meets a moving obstacle before the robot is at rest, and no later
    /// braking within the horizon is safe either
    /// ([`DwaParams::brake_before_blind_bets`](crate::DwaParams::brake_before_blind_bets));
    /// checked only for the best few bets (admissible, not passively safe, not meeting a
    /// turn-back) of a cycle where nothing better is admissible, false otherwise.
    #[serde(default)]
    pub blind_bet: bool,
    /// Index of the first prediction step (segment from pose k to pose k + 1) on which the
    /// robot's disc touches an obstacle; with [`Admissibility::Literal`](crate::Admissibility::Literal), on which the clearance
    /// falls below `radius + eq 11's margin`. `None` when none does.
    pub first_contact_step: Option<usize>,
    /// That first contact is with a moving obstacle.
    pub dynamic_contact: bool,
    /// Admissible when moving obstacles are left out (only these samples may evade).
    pub static_admissible: bool,
    /// Contacts were looked for only on the steps before the first one whose start leaves the
    /// robot room to brake (eq 11 read as the braking arc: held one control period, then
    /// braking), and none was found there (`first_contact_step` is `None`): a later contact
    /// cannot make the sample inadmissible, and nothing else read it (a margin kept and entered
    /// first, `D` measured to the margin, no moving obstacle any sample of this ω can meet).
    /// False: every step of the horizon was searched.
    #[serde(default)]
    pub contact_search_cut: bool,
    /// Scores: raw velocity and obstacle terms for every sample, the global term for admissible
    /// ones (else 0), the heading term, normalised terms and total for the samples of the class
    /// the cycle scored ([`DwaCycle::tier`](crate::DwaCycle::tier): with every preference switch
    /// off, the admissible ones), else 0. (The heading is not computed where nothing reads it.)
    pub scores: SampleScores,
}

/// Heading term `π - |wrap(φ - θ_end)|`; π when the end is on the goal.
pub(super) fn heading_score(end: Point2, yaw_end: f64, goal: Point2) -> f64 {
    let (dx, dy) = (goal.x - end.x, goal.y - end.y);
    if dx * dx + dy * dy <= 1e-18 {
        return std::f64::consts::PI;
    }
    std::f64::consts::PI - fast_wrap(dy.atan2(dx) - yaw_end).abs()
}

/// [`wrap_angle`] without `fmod` for the usual few turns; the same result up to rounding.
#[inline]
fn fast_wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a.abs() > 4.0 * TAU {
        return wrap_angle(a);
    }
    let mut a = a;
    while a > PI {
        a -= TAU;
    }
    while a <= -PI {
        a += TAU;
    }
    a
}

/// What the choice prefers among the samples (see [`tier`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Preference {
    /// [`DwaParams::reverse_only_to_escape`](crate::DwaParams::reverse_only_to_escape).
    pub reverse_last: bool,
    /// With `reverse_last`: the robot's velocity at the cycle's start when it is reversing
    /// (negative), else 0. A reversing sample faster than this (nearer to 0) eases the reverse.
    pub reversing_at_m_s: f64,
    /// [`DwaParams::passive_safety`](crate::DwaParams::passive_safety): a sample that would
    /// meet a moving obstacle if held, but from which the robot can brake safely, may be chosen.
    pub passive: bool,
}

/// The preference class of a sample, lower is better; `None` for a sample that is never
/// selected (it may still evade). 0: admissible, passively safe, keeps the margin, not
/// reversing; 1: the same without the margin; 2: the same reversing, but slower than the robot
/// reverses now; 3: the same reversing as fast as now or faster (or starting to); 4: admissible
/// but the robot could not brake safely from it; 5 (with passive safety): statically admissible
/// and passively safe, though holding it would meet a moving obstacle within the horizon; 6
/// (with [`DwaParams::brake_before_blind_bets`](crate::DwaParams::brake_before_blind_bets)): a
/// blind bet, admissible but braking from it meets a moving obstacle before the robot is at
/// rest, and braking after holding it longer does too (checked for the best few of class 4
/// only, in cycles whose best class is 4); 7: admissible, not safe to brake from,
/// and held it may meet an obstacle that turns back early. With every switch off (the paper
/// profile) the classes are exactly "admissible" (0) and nothing else.
///
/// Class 2 before 3: reversing is a way out, not a way to drive. Once a sample easing the
/// reverse is as safe as holding it, the robot brakes out of the reverse, and forward samples
/// come back into its window; ranked together, the velocity term (`|v|`) and the progress term
/// kept a robot reversing at full reverse speed along a new path that lay behind it, for
/// 20-90 s of a run (paper-30b, 10 of 14 timeouts of seeds 1-100).
///
/// Class 6 after 5: a blind bet commits the robot to a race against the obstacle that it can
/// only lose by driving into it, where braking now is safe. Soak seed 1 run 320: an obstacle
/// turned 0.5 m ahead and came down across the robot's way; the one admissible sample, the
/// hardest turn, passed in front of it if held, the robot took it at 0.42 m/s over the braking
/// samples that stopped short of the lane, found nothing admissible 0.7 s later and was met
/// at 0.35 m/s. A bet with an exit (braking once past the obstacle's lane is safe) keeps class
/// 4: ranked after braking, the robot stopped beside short, fast patrols it could then never
/// cross from rest (paper-30b seeds 35, 61).
///
/// Class 7 after 6: a sample of class 4 commits the robot to driving on (it cannot stop safely
/// any more); where driving on is safe only if a receding obstacle does not turn back before
/// the end nobody has seen it reach, braking (class 5) is the better bet. The robot crossed
/// right behind such obstacles at 0.3-0.5 m/s and was met by them on their way back (the paper
/// robot needs 2 s to stop from 0.4 m/s).
pub(super) fn tier(s: &SampleEvaluation, pref: Preference) -> Option<u8> {
    let reversing = pref.reverse_last && s.v_m_s < 0.0;
    if s.admissible {
        Some(match (s.passive_safe, s.keeps_margin, reversing) {
            (true, true, false) => 0,
            (true, false, false) => 1,
            (true, _, true) if s.v_m_s > pref.reversing_at_m_s => 2,
            (true, _, true) => 3,
            (false, _, _) if s.meets_turn_back => 7,
            (false, _, _) if s.blind_bet => 6,
            (false, _, _) => 4,
        })
    } else if pref.passive && s.static_admissible && s.passive_safe {
        Some(5)
    } else {
        None
    }
}

/// True when some forward sample is admissible (and passively safe) but does not keep the
/// margin: giving up some margin would let the robot drive on.
pub(super) fn forward_without_margin(records: &[SampleEvaluation]) -> bool {
    records
        .iter()
        .any(|s| s.v_m_s > 0.0 && s.admissible && s.passive_safe && !s.keeps_margin)
}

/// True when some sample is of class 5: met if held, but the robot can brake safely from it.
pub(super) fn brakes_safely_if_met(records: &[SampleEvaluation], pref: Preference) -> bool {
    records.iter().any(|s| tier(s, pref) == Some(5))
}

/// The indices of the `max` best samples of class 4 (bets on driving on), best first
/// ([`better`], after [`normalise`] over the class), into `order`: an insertion into a list
/// kept at most `max` long, so a buffer of that capacity never grows in the control loop.
pub(super) fn best_bets(
    records: &[SampleEvaluation],
    pref: Preference,
    max: usize,
    order: &mut Vec<usize>,
) {
    order.clear();
    if max == 0 {
        return;
    }
    for (i, s) in records.iter().enumerate() {
        if tier(s, pref) != Some(4) {
            continue;
        }
        // Where it goes: after every kept bet at least as good (stable for ties).
        let at = order
            .iter()
            .position(|&k| better(s, &records[k]))
            .unwrap_or(order.len());
        if at < max {
            if order.len() == max {
                order.pop();
            }
            order.insert(at, i);
        }
    }
}

/// The class byte of a sample of no class ([`class_byte`]).
const NO_CLASS: u8 = u8::MAX;

/// A sample's class ([`tier`]) as one byte, [`NO_CLASS`] for none: the evaluation keeps one per
/// record, which [`normalise`] and [`choose`] read (each read the class of every record again,
/// a few percent of a benchmark cycle).
#[inline]
pub(super) fn class_byte(s: &SampleEvaluation, pref: Preference) -> u8 {
    tier(s, pref).unwrap_or(NO_CLASS)
}

/// Every record's class byte ([`class_byte`]) into `classes`, and the best class: after a
/// record's flags changed.
pub(super) fn classify(
    records: &[SampleEvaluation],
    pref: Preference,
    classes: &mut Vec<u8>,
) -> Option<u8> {
    classes.clear();
    classes.extend(records.iter().map(|s| class_byte(s, pref)));
    best_class(classes)
}

/// The best class any sample reaches, from the class bytes.
pub(super) fn best_class(classes: &[u8]) -> Option<u8> {
    let best = classes.iter().copied().min().unwrap_or(NO_CLASS);
    (best != NO_CLASS).then_some(best)
}

/// Normalises the raw terms across the samples of class `chosen` (`classes`: one byte a record,
/// [`class_byte`]), their heading first computed by `heading(index, record)` (H, S, D by
/// method I, G' by method II when `with_global`) and sets each one's total
/// `α H + β S + γ D (+ η G')` (the others keep 0); returns how many samples are admissible.
/// With every preference switch off the class is the admissible set of eqs 13-16.
pub(super) fn normalise(
    records: &mut [SampleEvaluation],
    classes: &[u8],
    weights: &Weights,
    with_global: bool,
    chosen: Option<u8>,
    heading: impl Fn(usize, &SampleEvaluation) -> f64,
) -> usize {
    let mut sums = ScoreTerms::default();
    let admissible_count = records.iter().filter(|s| s.admissible).count();
    let Some(chosen) = chosen else {
        return admissible_count;
    };
    // The headings first, in a loop of their own: its `atan2` call (a libm call, which keeps
    // no floating-point register) then has little to save and restore around it.
    for (i, (s, &c)) in records.iter_mut().zip(classes).enumerate() {
        if c == chosen {
            s.scores.raw.heading = heading(i, s);
        }
    }
    for (s, &c) in records.iter().zip(classes) {
        if c != chosen {
            continue;
        }
        sums.heading += s.scores.raw.heading;
        sums.velocity += s.scores.raw.velocity;
        sums.obstacle += s.scores.raw.obstacle;
        sums.global += s.scores.raw.global;
    }
    for (s, &c) in records.iter_mut().zip(classes) {
        if c != chosen {
            continue;
        }
        let raw = s.scores.raw;
        let n = ScoreTerms {
            heading: normalise_method_i(raw.heading, sums.heading),
            velocity: normalise_method_i(raw.velocity, sums.velocity),
            obstacle: normalise_method_i(raw.obstacle, sums.obstacle),
            global: if with_global {
                normalise_method_ii(raw.global, sums.global)
            } else {
                0.0
            },
        };
        s.scores.normalised = n;
        s.scores.total = weights.heading * n.heading
            + weights.velocity * n.velocity
            + weights.obstacle * n.obstacle
            + weights.global * n.global;
    }
    admissible_count
}

/// Which sample a cycle commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Choice {
    /// The best admissible sample (index into the records).
    Selected(usize),
    /// No admissible sample, but some touch only a moving obstacle: the one whose first contact
    /// comes latest.
    Evading(usize),
    /// Neither: the caller falls back to [`fallback`].
    None,
}

/// The sample of class `chosen` (`classes`: one byte a record, [`class_byte`]) with the largest
/// total ([`better`]); with `hang_back` and class 7, the one whose braked stop is met latest
/// instead (ties: the least approach, then [`better`]). Failing that, with `evade`, the
/// statically admissible sample touching a moving obstacle whose first contact comes latest.
///
/// `hang_back` (the robot follows an obstacle receding ahead whose end was never seen): every
/// sample there is a bet on the obstacle not turning back, and the best score drove on at the
/// obstacle's own speed behind it until it turned (`corridor-head-on-reverse`: met at 0.21 m/s
/// in a 1 m corridor); hanging back keeps the room to brake and get out of its way. Crossing
/// behind a receding obstacle is left to the score: there driving on ends the exposure sooner
/// (ranking every class 7 cycle by the latest contact cost 4 reached runs of seeds 1-100).
pub(super) fn choose(
    records: &[SampleEvaluation],
    classes: &[u8],
    pref: Preference,
    chosen: Option<u8>,
    evade: bool,
    hang_back: bool,
    approach_m_s: impl Fn(&SampleEvaluation) -> f64,
) -> Choice {
    let mut best: Option<usize> = None;
    let latest = hang_back && chosen == Some(7);
    if let Some(chosen) = chosen {
        for (i, (s, &c)) in records.iter().zip(classes).enumerate() {
            let wins = |b: usize| {
                let o = &records[b];
                if !latest {
                    better(s, o)
                } else if s.passive_contact_s != o.passive_contact_s {
                    s.passive_contact_s > o.passive_contact_s
                } else if approach_m_s(s) != approach_m_s(o) {
                    approach_m_s(s) < approach_m_s(o)
                } else {
                    better(s, o)
                }
            };
            if c == chosen && best.is_none_or(wins) {
                best = Some(i);
            }
        }
    }
    if let Some(i) = best {
        return Choice::Selected(i);
    }
    if !evade {
        return Choice::None;
    }
    if pref.passive {
        // Nothing lets the robot brake safely: the statically admissible sample whose braked
        // stop is met latest (backing off, turning away, or at least coming to rest), so the
        // robot is never still driving into the obstacle when it arrives. Of samples met at the
        // same step, the one driving least toward the nearest moving obstacle: the score's
        // preference for speed had the robot accelerate at 3-5 cm/s toward a contact it could
        // not put off (paper-20-open seed 66, paper-40 seed 86, soak runs).
        let later = |a: &SampleEvaluation, b: &SampleEvaluation| {
            if a.passive_contact_s != b.passive_contact_s {
                return a.passive_contact_s > b.passive_contact_s;
            }
            let (pa, pb) = (approach_m_s(a), approach_m_s(b));
            if pa != pb { pa < pb } else { better(a, b) }
        };
        let mut pick: Option<usize> = None;
        for (i, s) in records.iter().enumerate() {
            if s.static_admissible && pick.is_none_or(|p| later(s, &records[p])) {
                pick = Some(i);
            }
        }
        if let Some(i) = pick {
            return Choice::Evading(i);
        }
    }
    let later = |a: &SampleEvaluation, b: &SampleEvaluation| {
        let (ka, kb) = (a.first_contact_step, b.first_contact_step);
        if ka != kb { ka > kb } else { better(a, b) }
    };
    let mut pick: Option<usize> = None;
    for (i, s) in records.iter().enumerate() {
        if s.dynamic_contact && s.static_admissible && pick.is_none_or(|p| later(s, &records[p])) {
            pick = Some(i);
        }
    }
    pick.map_or(Choice::None, Choice::Evading)
}

/// Deterministic order: larger total, then smaller |ω|, then larger v, then larger ω.
fn better(a: &SampleEvaluation, b: &SampleEvaluation) -> bool {
    if a.scores.total != b.scores.total {
        return a.scores.total > b.scores.total;
    }
    let (wa, wb) = (a.omega_rad_s.abs(), b.omega_rad_s.abs());
    if wa != wb {
        return wa < wb;
    }
    if a.v_m_s != b.v_m_s {
        return a.v_m_s > b.v_m_s;
    }
    a.omega_rad_s > b.omega_rad_s
}

/// No admissible sample: the window's speed nearest to 0, and its edge toward the goal; while
/// the window does not yet allow a stop, the turn rate that keeps the current arc's curvature
/// (`ω v_new / v_now`), so the robot brakes along the path it was driving, the one the last
/// cycle found clear, instead of turning into the unknown at speed.
pub(super) fn fallback(state: &RobotState, goal: Point2, window: &VelocityWindow) -> (f64, f64) {
    let v = 0.0f64.clamp(window.v_min_m_s, window.v_max_m_s);
    if v != 0.0 && state.v_m_s != 0.0 {
        let w = (state.omega_rad_s * v / state.v_m_s)
            .clamp(window.omega_min_rad_s, window.omega_max_rad_s);
        if w.is_finite() {
            return (v, w);
        }
    }
    let (dx, dy) = (goal.x - state.pose.x, goal.y - state.pose.y);
    let err = if dx.hypot(dy) <= 1e-9 {
        0.0
    } else {
        wrap_angle(dy.atan2(dx) - state.pose.yaw)
    };
    let w = if err > 0.0 {
        window.omega_max_rad_s
    } else if err < 0.0 {
        window.omega_min_rad_s
    } else {
        0.0f64.clamp(window.omega_min_rad_s, window.omega_max_rad_s)
    };
    (v, w)
}
