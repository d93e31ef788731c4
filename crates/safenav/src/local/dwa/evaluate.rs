//! The DWA's prediction and admissibility (eqs 8, 11-12, 16): the unit path of each ω, the
//! trajectory of each sample traced against the static index and the dynamic obstacles, with
//! Lipschitz bounds deciding most steps and exact clearances the rest.

use crate::geometry::{Point2, Pose2, wrap_angle};
use crate::local::LocalRequest;
use crate::local::dwa::index::{StaticIndex, StaticQuery};
use crate::local::dwa::params::{Admissibility, DwaParams, ObstacleTerm};
use crate::local::dwa::score::SampleEvaluation;
use crate::local::dwa::{fmax, fmin};
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::local::robot::{RobotLimits, VelocityWindow};

mod chord;
mod contact;
mod cycle;
mod heading;
mod known;
mod passive;
mod sample;
mod sweep;
use chord::ChordCache;
use contact::{clearance_term, contact_search_end, first_dynamic_contact, first_static_contact};
pub(super) use cycle::evaluate_samples;
pub(super) use heading::HeadingFrames;
use known::{Known, KnownRows};
use passive::{PassiveFan, brakes_safely, held_meets_turn_back, is_blind_bet};
use sample::Sample;
use sweep::DynamicSweep;

/// Per-trajectory scratch, sized `steps + 1`.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    /// Per ω: the unit path `U_k = Σ_{j<k} (cos θ_j, sin θ_j)`, so that the pose k of a sample
    /// is `p0 + v dt U_k` (eq 8 summed).
    pub(super) unit: Vec<Point2>,
    /// Time of each pose at which dynamic obstacles are placed: `k dt`, or 0 when they are not
    /// predicted.
    times: Vec<f64>,
    /// Per pose of the sample being evaluated: its exact static clearance capped at the
    /// sample's cap, or -1 while not computed.
    exact: Vec<f64>,
    /// Every entry of `exact` from this pose on (to the last) is -1: each sample resets only
    /// the poses before it that it reads, where resetting every pose it reads cost 3% of a
    /// benchmark cycle (traces end at their contact, so they write few).
    exact_clean_from: usize,
    /// Per pose: the last exact static clearance computed there by an earlier sample
    /// ([`KnownRows`]).
    known: KnownRows,
    /// Per ω: the steps before this one are clear of static obstacles for every sample of it,
    /// even with the static margin ([`contact::fan_clear_prefix`]).
    static_from: usize,
    /// Per ω, moving obstacles held where they are: the steps before this one keep every
    /// sample of it clear of them, with any threshold of its dynamic traces
    /// ([`contact::held_clear_prefix`]).
    held_clear_to: usize,
    /// Per ω: the moving obstacles no sample of it can meet when braking ([`PassiveFan`]).
    passive_fan: PassiveFan,
    /// Per ω: the steps each moving obstacle may touch ([`DynamicSweep`]).
    sweep: DynamicSweep,
    /// Per ω: the unit path's deviation from its chords ([`ChordCache`]).
    chords: ChordCache,
    /// Per ω of the cycle: where its heading term is measured ([`HeadingFrames`]).
    pub(super) headings: HeadingFrames,
    /// Every ω's unit path of the cycle, ω-major ([`unit_paths`]).
    unit_paths: Vec<Point2>,
}

impl Scratch {
    /// Buffers for trajectories of `steps` steps, cycles of up to `max_v_samples` v samples
    /// and `max_w_samples` ω samples.
    pub(super) fn new(steps: usize, max_v_samples: usize, max_w_samples: usize) -> Self {
        Self {
            unit: vec![Point2::default(); steps + 1],
            times: vec![0.0; steps + 1],
            exact: vec![0.0; steps + 1],
            exact_clean_from: steps + 1,
            known: KnownRows::with_capacity(steps, max_v_samples),
            static_from: 0,
            held_clear_to: 0,
            passive_fan: PassiveFan::default(),
            sweep: DynamicSweep::default(),
            chords: ChordCache::default(),
            headings: HeadingFrames::default(),
            unit_paths: Vec::with_capacity(max_w_samples * (steps + 1)),
        }
    }
}

/// Constants of one cycle's trajectory evaluation.
#[derive(Debug, Clone, Copy)]
pub(super) struct EvalConfig {
    radius: f64,
    decel: f64,
    angular_decel: f64,
    obstacle_cap: f64,
    admissibility: Admissibility,
    obstacle_term: ObstacleTerm,
    predict_dynamic: bool,
    /// [`DwaParams::dynamic_contact_inadmissible`].
    pub(super) strict_dynamic: bool,
    /// The control period (s): a command is held this long before braking can start.
    period: f64,
    /// Prediction step (s).
    pub(super) dt: f64,
    steps: usize,
    /// The pose (`1..=steps`) at which the heading term is measured
    /// ([`DwaParams::heading_step`]; [`EvalConfig::set_heading_step`]).
    heading_step: usize,
    /// The robot's top speed (m/s, either direction) and turn rate (rad/s), for the heading
    /// step.
    max_speed: f64,
    max_omega: f64,
    /// The robot's position: where every trajectory starts.
    start: Point2,
    /// Exact clearance of `start` (m), capped at the cycle's largest cap.
    start_clearance: f64,
    /// Slack (m) of the bounds derived from [`Known`] values: 1 nm plus 1e-12 of the start's
    /// coordinates, far above the rounding of the positions (about 1e-16 of them), so that a
    /// decision taken from a bound is the one the exact test takes.
    known_slack: f64,
    /// The margin the request asks for (m, >= 0; 0 without [`DwaParams::keep_margin`]): an
    /// upper bound of the two below, used to size the exact queries.
    margin_request: f64,
    /// The static margin of this cycle (m): the requested one, but never more than the robot's
    /// gap now (less 0.01 mm), so that a robot already inside the margin may keep its distance
    /// without being asked to get out first. 0: no margin test.
    margin_static: f64,
    /// The margin from moving obstacles (m); 0: no margin test.
    margin_dynamic: f64,
    /// Nothing but admissibility reads a static contact's step when no moving obstacle can
    /// meet a sample: eq 11 is read as the braking arc and `D` as the arc before the margin
    /// ([`contact_search_end`]).
    contact_to_braking: bool,
    /// [`DwaParams::passive_safety`], and how long a braked robot must stay untouched at rest
    /// ([`DwaParams::rest_horizon_s`]).
    passive: bool,
    rest_s: f64,
}

impl EvalConfig {
    /// The constants of a cycle from `start` whose command is held for `period_s`; the start's
    /// clearance is set by [`prepare_query`].
    pub(super) fn new(
        limits: &RobotLimits,
        params: &DwaParams,
        steps: usize,
        period_s: f64,
        start: Point2,
    ) -> Self {
        Self {
            radius: limits.radius_m,
            decel: limits.linear_decel_m_s2,
            angular_decel: limits.angular_accel_rad_s2,
            obstacle_cap: params.obstacle_cap_m,
            admissibility: params.admissibility,
            obstacle_term: params.obstacle_term,
            predict_dynamic: params.predict_dynamic_obstacles,
            strict_dynamic: params.dynamic_contact_inadmissible,
            period: period_s,
            dt: params.dt_s,
            steps,
            heading_step: steps,
            max_speed: limits.max_speed_m_s.max(-limits.min_speed_m_s),
            max_omega: limits.max_angular_speed_rad_s,
            start,
            start_clearance: 0.0,
            known_slack: 1e-9 + 1e-12 * (start.x.abs() + start.y.abs()),
            margin_request: 0.0,
            margin_static: 0.0,
            margin_dynamic: 0.0,
            contact_to_braking: params.admissibility == Admissibility::BrakingArc
                && params.obstacle_term == ObstacleTerm::ArcToContact,
            passive: params.passive_safety && params.admissibility == Admissibility::BrakingArc,
            rest_s: params.rest_horizon_s,
        }
    }

    /// Sets the pose at which the heading is measured for a cycle sampling `window`.
    pub(super) fn set_heading_step(&mut self, params: &DwaParams, window: &VelocityWindow) {
        let top = window.v_max_m_s.abs().max(window.v_min_m_s.abs());
        self.heading_step = params
            .heading_step(
                self.max_speed,
                top,
                self.decel,
                self.max_omega,
                self.angular_decel,
            )
            .clamp(1, self.steps);
    }

    /// The static margin of this cycle (m).
    pub(super) fn static_margin(&self) -> f64 {
        self.margin_static
    }

    /// Lowers the static and dynamic margins to at most `margin_m` (the narrow-gap fallback:
    /// the exact queries prepared for the larger margin stay valid).
    pub(super) fn lower_margin(&mut self, margin_m: f64) {
        self.margin_static = self.margin_static.min(margin_m.max(0.0));
        self.margin_dynamic = self.margin_dynamic.min(margin_m.max(0.0));
    }

    /// Sets the clearance margin the cycle keeps (`margin_m`, finite and >= 0), when
    /// [`DwaParams::keep_margin`] is on and eq 11 is read as the braking arc; otherwise no
    /// margin is kept. Call before [`prepare_query`].
    pub(super) fn set_margin(&mut self, params: &DwaParams, margin_m: f64) {
        let on = params.keep_margin && self.admissibility == Admissibility::BrakingArc;
        self.margin_request = if on { margin_m.max(0.0) } else { 0.0 };
        self.margin_dynamic = self.margin_request;
    }

    /// Braking-arc admissibility for a first contact after arc length `d` (known to the start
    /// of the step that touches): the command is held for one control period, then the robot
    /// brakes, and the next cycle knows the contact only to its own step, so it must stop
    /// within `d` after driving `|v| (T + Δt)`: `|v| (T + Δt) + v² / 2v̇_b <= d` (Fox et al.'s
    /// `v <= sqrt(2 d v̇_b)` plus the period and step they leave out; without them a robot
    /// creeping toward a wall reached a state from which no admissible command was left), and
    /// eq 11's `ω² <= 2 d ω̇_b`.
    ///
    /// (`stop_arc_m`: [`Self::stop_arc`] of `v`, computed once per sample.)
    #[inline]
    fn brakes_within(&self, stop_arc_m: f64, w: f64, d: f64) -> bool {
        stop_arc_m <= d && w * w <= 2.0 * d * self.angular_decel
    }

    /// `|v| (T + Δt) + v² / 2v̇_b` of [`Self::brakes_within`] (m).
    #[inline]
    fn stop_arc(&self, v: f64) -> f64 {
        v.abs() * (self.period + self.dt) + v * v / (2.0 * self.decel)
    }

    /// Contact threshold on the centre path's clearance for `(v, ω)`.
    fn threshold(&self, v: f64, w: f64) -> f64 {
        match self.admissibility {
            Admissibility::Literal => {
                let brake = v * v / (2.0 * self.decel);
                let turn = w * w / (2.0 * self.angular_decel);
                self.radius + fmax(brake, turn)
            }
            Admissibility::BrakingArc => self.radius,
        }
    }
}

/// What the evaluation of one trajectory found.
struct Evaluated {
    admissible: bool,
    /// The first contact is with a moving obstacle.
    dynamic_contact: bool,
    /// Admissible against the static obstacles alone.
    static_admissible: bool,
    first_contact_step: Option<usize>,
    /// [`SampleEvaluation::contact_search_cut`].
    contact_search_cut: bool,
    obstacle_m: f64,
    /// Admissible with the cycle's clearance margin added to the contact threshold (true when
    /// no margin is kept).
    keeps_margin: bool,
    /// Arc before the margin is entered (m, capped at `D_max`).
    margin_free_arc_m: f64,
    /// Holding the command one period and then braking to rest along its arc, and resting there
    /// for the rest horizon, meets no moving obstacle (true without passive safety).
    passive_safe: bool,
    /// When braking (and resting) from it first meets a moving obstacle (s; infinite: never).
    passive_contact_s: f64,
    /// [`SampleEvaluation::meets_turn_back`].
    meets_turn_back: bool,
}

/// An exact clearance is searched up to `threshold + CERTIFY_STEPS · step`, so that one value can
/// certify that many steps ahead (larger caps cost a wider search; 16 measured best).
const CERTIFY_STEPS: f64 = 16.0;

/// How far from the robot an exact query of a cycle can look: the farthest predicted position
/// plus the largest cap of any query.
fn query_reach(cfg: &EvalConfig, v_abs: f64, w_abs: f64) -> f64 {
    v_abs * cfg.dt * cfg.steps as f64 + largest_cap(cfg, v_abs, w_abs)
}

/// The largest cap of any exact query of a cycle whose samples stay within `|v| <= v_abs`,
/// `|ω| <= w_abs`: the obstacle term's, or a contact threshold plus the certified steps.
fn largest_cap(cfg: &EvalConfig, v_abs: f64, w_abs: f64) -> f64 {
    (cfg.obstacle_cap + cfg.radius).max(
        cfg.threshold(v_abs, w_abs)
            + cfg.margin_request
            + (CERTIFY_STEPS * v_abs * cfg.dt).max(1e-3),
    )
}

/// The unit path of eq 8 for `ω`: `U_0 = 0`, `U_{k+1} = U_k + (cos θ_k, sin θ_k)` with
/// `θ_k = yaw + k ω dt`, the directions by exact rotation (one `sin_cos` per ω).
#[inline]
fn unit_path(yaw: f64, w: f64, dt: f64, unit: &mut [Point2]) {
    let (sw, cw) = (w * dt).sin_cos();
    let (mut s, mut c) = yaw.sin_cos();
    let mut u = Point2::default();
    let mut it = unit.iter_mut();
    if let Some(first) = it.next() {
        *first = u;
    }
    for out in it {
        u = Point2::new(u.x + c, u.y + s);
        *out = u;
        let c2 = c * cw - s * sw;
        s = s * cw + c * sw;
        c = c2;
    }
}

/// [`unit_path`] of every ω of `ws`, into `out` (ω-major, `steps + 1` poses each): the same
/// products and sums in the same order for each ω, so the same bits, but four ω's rotations
/// interleaved. One ω's rotation is a chain of dependent products (a step waits on the one
/// before): computed alone at the start of each ω's samples, it held them up (a fifth of the
/// paper profile's cruise cycle, 1-2% of the safenav ones), where four chains side by side fill
/// the same cycles.
fn unit_paths(yaw: f64, ws: &[f64], dt: f64, steps: usize, out: &mut Vec<Point2>) {
    let len = steps + 1;
    out.clear();
    out.resize(ws.len() * len, Point2::default());
    let (s0, c0) = yaw.sin_cos();
    let mut groups = ws.chunks_exact(4).zip(out.chunks_exact_mut(4 * len));
    for (w, paths) in &mut groups {
        let (a, rest) = paths.split_at_mut(len);
        let (b, rest) = rest.split_at_mut(len);
        let (c, d) = rest.split_at_mut(len);
        let rot = [0, 1, 2, 3].map(|i| (w[i] * dt).sin_cos());
        let mut dir = [(s0, c0); 4];
        let mut u = [Point2::default(); 4];
        // (Pose 0 is the start, `U_0 = 0`.)
        for (((a, b), c), d) in a.iter_mut().zip(b).zip(c).zip(d).skip(1) {
            for lane in 0..4 {
                let ((s, c), (sw, cw)) = (dir[lane], rot[lane]);
                u[lane] = Point2::new(u[lane].x + c, u[lane].y + s);
                dir[lane] = (s * cw + c * sw, c * cw - s * sw);
            }
            (*a, *b, *c, *d) = (u[0], u[1], u[2], u[3]);
        }
    }
    // The last ω's, fewer than four, one at a time.
    let done = ws.len() / 4 * 4;
    for (&w, path) in ws[done..]
        .iter()
        .zip(out[done * len..].chunks_exact_mut(len))
    {
        unit_path(yaw, w, dt, path);
    }
}

/// Position k of a sample: `p0 + (v dt) U_k`.
#[inline]
fn pose_point(p0: Point2, step_m: f64, u: Point2) -> Point2 {
    Point2::new(p0.x + step_m * u.x, p0.y + step_m * u.y)
}

/// A step length (m) with its reciprocal, computed once per sample (or per obstacle of a
/// sample), so that counting the whole steps a free distance certifies costs a multiplication:
/// the count is on the tracing loops' critical path (the next step to test depends on it), where
/// a division's latency showed (2-7% of the cycle, `dwa_loop` user time).
#[derive(Debug, Clone, Copy)]
pub(super) struct StepLen {
    /// The step (m, >= 0).
    m: f64,
    /// `1 / m`, or 0 when `m` is 0.
    inv: f64,
}

impl StepLen {
    #[inline]
    pub(super) fn new(m: f64) -> Self {
        Self {
            m,
            inv: if m > 0.0 { 1.0 / m } else { 0.0 },
        }
    }

    /// Whole steps that fit in `free` (m), rounded down with a relative margin so that rounding
    /// never certifies one step too many; 0 when the step is 0. The product `free * inv` is
    /// within 3e-16 relative of `free / m`, far inside the 1e-12 taken off, so the count is never
    /// more than the exact quotient's floor (it may be one less than the division's count only
    /// where `free / m` is within 1e-15 relative of a whole number: a shorter skip tests more
    /// steps, each decided as before, so the results are the same).
    #[inline]
    pub(super) fn within(self, free: f64) -> usize {
        // Less than one step free: 0 without the product (`free / m < 1` truncates to 0 anyway),
        // the common case near obstacles.
        if free.is_nan() || free < self.m {
            return 0;
        }
        if self.m > 0.0 && free > 0.0 {
            // Positive, so truncation is floor (and avoids a libm call without SSE4.1).
            let q = free * self.inv * (1.0 - 1e-12);
            if q < 1e9 {
                q as i64 as usize
            } else {
                1_000_000_000
            }
        } else {
            0
        }
    }
}

/// Builds this cycle's static index around the robot, wide enough for every exact query the
/// samples of `window` can make (and reserved once for the widest window the limits allow, so
/// later cycles do not allocate), and sets the start's clearance in `cfg`.
pub(super) fn prepare_query<'a>(
    index: &'a mut StaticIndex,
    view: &ObstacleView<'a>,
    limits: &RobotLimits,
    window: &VelocityWindow,
    cfg: &mut EvalConfig,
) -> StaticQuery<'a> {
    let r = view.clearance_map().resolution_m();
    let v_abs = window.v_min_m_s.abs().max(window.v_max_m_s.abs());
    let w_abs = window
        .omega_min_rad_s
        .abs()
        .max(window.omega_max_rad_s.abs());
    let half = query_reach(cfg, v_abs, w_abs) + r;
    let lim_half = query_reach(
        cfg,
        limits.min_speed_m_s.abs().max(limits.max_speed_m_s),
        limits.max_angular_speed_rad_s,
    ) + r;
    let per_axis = |n: usize| {
        ((2.0 * lim_half / r).ceil() as usize)
            .saturating_add(3)
            .min(n)
    };
    let (cw, ch) = (
        per_axis(view.clearance_map().width()),
        per_axis(view.clearance_map().height()),
    );
    index.reserve(cw.saturating_mul(ch), cw);
    let query = index.prepare(view, cfg.start, half);
    cfg.start_clearance = query.exact(cfg.start, largest_cap(cfg, v_abs, w_abs));
    cfg.margin_static = cfg
        .margin_request
        .min(cfg.start_clearance - cfg.radius - 1e-5)
        .max(0.0);
    query
}

/// Checks the bets `order` names (indices into `records`, best first) for blind bets
/// ([`SampleEvaluation::blind_bet`], [`DwaParams::brake_before_blind_bets`]), marking each
/// one found, and returns the first with an exit: braking from it now is met while the robot
/// still moves, but braking after holding it longer is safe, or braking is met only at rest.
/// The check costs up to four braking manoeuvres per bet with no obstacle skipped by the per-ω
/// fan: checking every bet of a cycle (55 with nothing safe to brake from, soak seed 1 run 551)
/// took up to 0.7 ms, so the caller checks the best few only.
pub(super) fn first_bet_with_exit(
    request: &LocalRequest<'_>,
    cfg: &EvalConfig,
    scratch: &mut Scratch,
    records: &mut [SampleEvaluation],
    order: &[usize],
) -> Option<usize> {
    let dynamic = request.view.dynamic();
    let yaw = request.state.pose.yaw;
    for &i in order {
        let r = &mut records[i];
        unit_path(yaw, r.omega_rad_s, cfg.dt, &mut scratch.unit);
        let s = Sample::new(cfg, r.v_m_s, r.omega_rad_s);
        r.blind_bet = is_blind_bet(dynamic, scratch, cfg, &s, r.v_m_s, r.passive_contact_s);
        if !r.blind_bet {
            return Some(i);
        }
    }
    None
}

/// The predicted trajectory of the command `(v, ω)` from `pose`: `steps + 1` poses of eq 8,
/// written into `out` (`unit` is overwritten with the command's unit path).
pub(super) fn trace(
    pose: Pose2,
    v: f64,
    w: f64,
    cfg: &EvalConfig,
    unit: &mut [Point2],
    out: &mut Vec<Pose2>,
) {
    unit_path(pose.yaw, w, cfg.dt, unit);
    out.clear();
    let p0 = pose.position();
    let mut yaw = pose.yaw;
    for (k, u) in unit.iter().enumerate() {
        let p = pose_point(p0, v * cfg.dt, *u);
        out.push(Pose2::new(p.x, p.y, wrap_angle(yaw)));
        if k < cfg.steps {
            yaw += w * cfg.dt;
        }
    }
}

/// Admissibility and obstacle term of the trajectory of `(v, ω)` from the robot (unit path in
/// `sc.unit`).
///
/// Bounds are traced along the path: a point whose clearance is at least `c` certifies every
/// point within arc length `c - threshold` as clear (the path is 1-Lipschitz in arc length and
/// clearance is 1-Lipschitz in space), so whole runs of steps are skipped on one bound, and exact
/// values are computed only where a bound cannot decide.
///
/// `MARGIN`: the cycle may keep a margin; false only when both of `cfg`'s margins are 0.
/// `BRAKING`: `cfg`'s admissibility is [`Admissibility::BrakingArc`] (else the literal one).
// Inlined into the cycle's loop ([`cycle`]): kept out of line it cost 5-20%, and from that
// module the compiler no longer inlines it on its own (+5 to +20% instructions).
#[inline(always)]
fn evaluate<const MARGIN: bool, const BRAKING: bool>(
    q: &StaticQuery<'_>,
    dynamic: &[DynamicObstacle],
    sc: &mut Scratch,
    cfg: &EvalConfig,
    v: f64,
    w: f64,
) -> Evaluated {
    let s = Sample::new(cfg, v, w);
    let n = cfg.steps;
    let adm = if BRAKING {
        Admissibility::BrakingArc
    } else {
        Admissibility::Literal
    };
    debug_assert_eq!(adm, cfg.admissibility);
    // The static traces read the poses from the ω's clear prefix on, the clearance term all
    // but the start: only those are reset (stores were 2% of the cycle), and of them only the
    // ones an earlier sample may have written.
    let from = sc.static_from;
    let reset_from = match cfg.obstacle_term {
        ObstacleTerm::Clearance => 1,
        ObstacleTerm::ArcToContact => from.max(1),
    }
    .min(n);
    if reset_from < sc.exact_clean_from {
        sc.exact[reset_from..sc.exact_clean_from].fill(-1.0);
        sc.exact_clean_from = reset_from;
    }
    // The margin pass first: its threshold and cap are the larger, so the exact values it
    // caches (capped at its cap: "at least") stay valid lower bounds for the contact pass.
    // (A reference, not a copy: the copy's wide loads of the narrow stores that had just built
    // `s` stalled on store forwarding, 2-3% of the cycle.)
    let with_margin;
    let sm = if MARGIN && cfg.margin_static > 0.0 {
        with_margin = Sample::with_margin(cfg, v, w, cfg.margin_static);
        &with_margin
    } else {
        &s // the same values (`thr + 0`)
    };
    // Every trajectory starts at the robot: its clearance is computed once per cycle.
    sc.exact[0] = fmin(cfg.start_clearance, sm.cap);
    // The ω's first steps are clear for every sample of it (with the margin too): the traces
    // start after them. They write exact values only at the poses of the steps they test, up
    // to the end of the last one's contact step (the margin pass's contact comes first), or of
    // the steps searched; `cut`: [`SampleEvaluation::contact_search_cut`].
    let (static_margin, static_contact, written_to, cut) = if MARGIN && cfg.margin_static > 0.0 {
        match first_static_contact(q, sc, cfg, sm, (from, n)) {
            // No contact within the margin means none at all.
            None => (None, None, n + 1, false),
            // After the margin's, a contact is looked for only where it could still make the
            // sample inadmissible, when nothing else reads it.
            Some(m) => {
                // (Most often the margin is entered after that step: no search at all.)
                let to = contact_search_end(sc, cfg, dynamic, &s, (v, w));
                let contact = if m < to {
                    first_static_contact(q, sc, cfg, &s, (m, to))
                } else {
                    None
                };
                match contact {
                    Some(k) => (Some(m), Some(k), k + 2, false),
                    None => (Some(m), None, m.max(to) + 2, to < n),
                }
            }
        }
    } else {
        let c = first_static_contact(q, sc, cfg, &s, (from, n));
        (c, c, c.map_or(n + 1, |k| k + 2), false)
    };
    sc.exact_clean_from = sc.exact_clean_from.max(written_to.min(n + 1));
    let (contact, dynamic_contact) = first_dynamic_contact(dynamic, sc, cfg, &s, static_contact);
    let dynamic_margin = if MARGIN && cfg.margin_dynamic > 0.0 && !dynamic.is_empty() {
        let sd = Sample::with_margin(cfg, v, w, cfg.margin_dynamic);
        first_dynamic_contact(dynamic, sc, cfg, &sd, None).0
    } else if dynamic_contact {
        contact
    } else {
        None
    };
    // `brakes_within` for this sample, its division done once.
    let stop_arc = cfg.stop_arc(v);
    let brakes_in = |d: f64| cfg.brakes_within(stop_arc, w, d);
    let brakes_before = |k: Option<usize>| k.is_none_or(|k| brakes_in(s.arc_m(k)));
    let static_admissible = match (adm, static_contact) {
        (_, None) => true,
        (Admissibility::Literal, Some(_)) => false,
        (Admissibility::BrakingArc, Some(k)) => brakes_in(s.arc_m(k)),
    };
    let keeps_margin = adm == Admissibility::Literal
        || (brakes_before(static_margin)
            && (!MARGIN || cfg.margin_dynamic <= 0.0 || dynamic_margin.is_none()));
    let passive_contact_s = if !cfg.passive || dynamic.is_empty() || !static_admissible {
        f64::INFINITY
    } else {
        PassiveFan::ensure(sc, dynamic, cfg);
        brakes_safely(dynamic, sc, cfg, &s, v)
    };
    let passive_safe = passive_contact_s == f64::INFINITY;
    let margin_contact = match (static_margin, dynamic_margin) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let margin_free_arc_m =
        margin_contact.map_or(cfg.obstacle_cap, |k| fmin(s.arc_m(k), cfg.obstacle_cap));
    let touched = |admissible: bool, obstacle_m: f64| Evaluated {
        admissible,
        dynamic_contact,
        static_admissible,
        first_contact_step: contact,
        contact_search_cut: cut,
        obstacle_m,
        keeps_margin,
        margin_free_arc_m,
        passive_safe,
        passive_contact_s,
        meets_turn_back: false,
    };
    // `D` is the arc driven before the footprint enters the margin (before it touches when no
    // margin is kept): measured to the contact, nothing kept the robot from driving up to a
    // wall inside its margin, where standing still then scored best.
    let arc_term = || margin_free_arc_m;
    let mut e = match (adm, contact) {
        (Admissibility::Literal, Some(_)) => touched(false, 0.0),
        (Admissibility::BrakingArc, Some(k)) => {
            let d = s.arc_m(k);
            touched(
                brakes_in(d) && !(dynamic_contact && cfg.strict_dynamic),
                match cfg.obstacle_term {
                    ObstacleTerm::Clearance => 0.0,
                    ObstacleTerm::ArcToContact => arc_term(),
                },
            )
        }
        (_, None) => touched(
            true,
            match cfg.obstacle_term {
                ObstacleTerm::ArcToContact => arc_term(),
                ObstacleTerm::Clearance => clearance_term(q, dynamic, sc, cfg, &s),
            },
        ),
    };
    // Only a sample the robot could not brake safely from is a bet on driving on (class 4, 6
    // or 7 of `score::tier`): rare, so checked only there.
    if e.admissible && !e.passive_safe {
        e.meets_turn_back = held_meets_turn_back(dynamic, sc, cfg, &s);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interleaved unit paths are [`unit_path`]'s, bit for bit, for any count of ω's
    /// (whole groups of four and the rest).
    #[test]
    fn unit_paths_are_unit_path_bit_for_bit() {
        let (steps, dt) = (30, 0.1);
        for count in [0, 1, 3, 4, 5, 8, 21] {
            let ws: Vec<f64> = (0..count).map(|i| -0.9 + 0.137 * i as f64).collect();
            let mut all = Vec::new();
            unit_paths(0.73, &ws, dt, steps, &mut all);
            assert_eq!(all.len(), count * (steps + 1));
            let mut one = vec![Point2::default(); steps + 1];
            for (i, &w) in ws.iter().enumerate() {
                unit_path(0.73, w, dt, &mut one);
                let got = &all[i * (steps + 1)..(i + 1) * (steps + 1)];
                for (a, b) in got.iter().zip(&one) {
                    assert_eq!(
                        (a.x.to_bits(), a.y.to_bits()),
                        (b.x.to_bits(), b.y.to_bits())
                    );
                }
            }
        }
    }
}
