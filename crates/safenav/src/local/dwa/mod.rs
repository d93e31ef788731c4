//! The Dynamic Window Approach (eqs 8-16), with the fusion's global path term (eq 21).
//!
//! The algorithm, its accuracy and its cost are documented on [`Dwa`]. One cycle is a pipeline
//! of small steps, one file each: the window and its samples ([`window`]), the static index of
//! the reachable cells ([`index`]), prediction and admissibility of every sample
//! ([`evaluate`]), normalisation and choice ([`score`]); the parameters are in [`params`].

mod evaluate;
mod index;
mod params;
mod score;
mod window;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_choice;

pub use params::{
    Admissibility, DwaParams, HeadingPoint, MAX_SAMPLES, MAX_STEPS, MAX_TRAJECTORY_STEPS,
    ObstacleTerm, Sampling, Weights,
};
pub use score::{SampleEvaluation, SampleScores, ScoreTerms};

use crate::geometry::{Pose2, fmax, fmin};
use crate::local::obstacles::DynamicObstacle;
use crate::local::robot::{RobotLimits, RobotState, VelocityWindow};
use crate::local::{LocalCommand, LocalError, LocalOutcome, LocalPlanner, LocalRequest};
use evaluate::{EvalConfig, Scratch};
use index::StaticIndex;
use score::Choice;

/// How much of the margin one narrow-gap retry gives up (m), and how many retries one cycle
/// may make.
const MARGIN_STEP_M: f64 = 0.001;
const MARGIN_RETRIES: u32 = 6;

/// What the last cycle sampled and found, beside its command ([`Dwa::last_cycle`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DwaCycle {
    /// The window that was sampled (`V_m ∩ V_d` over the request's `dt_s`, with the
    /// stop-at-goal cap when it applied).
    pub window: VelocityWindow,
    /// Admissible samples.
    pub admissible_count: usize,
    /// Scores of the chosen sample (`None` unless the outcome is
    /// [`LocalOutcome::Selected`]).
    pub scores: Option<SampleScores>,
    /// The preference class the command was chosen from (step 6 of [`Dwa`]): 0 keeps the margin
    /// and can brake safely, 1 gives up the margin, 2 reverses slower than the robot does now,
    /// 3 reverses as fast or faster, 4 cannot brake safely, 5 would meet a moving obstacle if
    /// held but can brake safely, 6 a blind bet (cannot brake safely, now or later, and braking
    /// is met while still moving), 7 cannot brake safely and may meet an obstacle that turns
    /// back early if held; `None` when evading or falling back.
    pub tier: Option<u8>,
}

/// How many of a cycle's best bets are checked for an exit
/// ([`DwaParams::brake_before_blind_bets`]): when none of them has one, the robot brakes
/// safely if it can. Bounds the check at 32 braking manoeuvres a cycle.
const BLIND_BET_CHECKS: usize = 8;

/// The Dynamic Window Approach local planner (eqs 8-16, with eq 21's global term). Holds its
/// buffers across cycles.
///
/// One cycle ([`LocalPlanner::command`]):
/// 1. **Window.** `V_m ∩ V_d` (eqs 9-10, [`RobotLimits::reachable_window`]) over the request's
///    `dt_s`; with the stop-at-goal switch and a braking room `g`, also `|v| <= sqrt(2 v̇_b g)`
///    (when that leaves nothing, the window's speed nearest to it: hardest braking).
/// 2. **Samples.** [`Sampling::Resolution`]: on each axis, the window's two edges plus the lattice
///    `current + k · res` strictly inside the window (so the current velocity and its neighbours
///    at the resolution are always sampled; lattice points within `res · 1e-6` of an edge are
///    merged into it). [`Sampling::Counts`]: `n` evenly spaced values from edge to edge (both
///    included; `n = 1` samples the current velocity clamped into the window). Either way, an
///    axis whose window contains 0 in its interior also samples exactly 0 (a sample within
///    `1e-6` of a step of it is moved onto it): ω = 0 drives straight, v = 0 stops a robot that
///    may reverse. Samples are the product `v × ω`, each axis ascending.
/// 3. **Prediction.** Constant `(v, ω)` for `steps = ceil(horizon / dt)` steps of eq 8
///    ([`crate::step`]): a polyline of `steps + 1` poses starting at the current pose.
/// 4. **Admissibility** (eqs 11-12), on the continuous polyline, robot = disc of `radius_m`,
///    contact = clearance of the centre path `< radius_m` (static squares, the map's outside, and
///    dynamic obstacles, moving with the robot along each step when predicted):
///    - [`Admissibility::Literal`] (paper): the disc never touches an obstacle AND eq 11 holds
///      with `d` = the trajectory's clearance from the robot's surface (`clearance - radius`):
///      `|v| <= sqrt(2 d v̇_b)` and `|ω| <= sqrt(2 d ω̇_b)`. Together: the centre path keeps
///      clearance `>= radius + max(v²/2v̇_b, ω²/2ω̇_b)`.
///    - [`Admissibility::BrakingArc`] (safenav, Fox-Burgard-Thrun): `d` = arc length driven
///      before the first contact (to the start of the first step that touches; infinite without
///      contact); admissible iff `|v| <= sqrt(2 d v̇_b)` and `|ω| <= sqrt(2 d ω̇_b)`. A trajectory
///      that touches late stays admissible but scores `D = 0`.
/// 5. **Scores** over the admissible set (eqs 13-16, 21), each normalised across the set:
///    heading `H = π - |wrap(φ - θ_end)|` (φ the bearing from the end position to the local
///    goal; `H = π` when the end is on the goal; with [`HeadingPoint::BrakingTime`] the pose
///    of [`DwaParams::heading_step`] instead of the end), method I; velocity `S = |v|`, method I;
///    obstacle `D` = the smallest clearance from the robot's surface at the predicted positions
///    (eq 16: "the predicted position of the robot"), clamped to `[0, D_max]`, and 0 for a
///    trajectory with a contact, method I; global `G' = F(p_end)` from the caller (smaller is
///    better), method II. Method I is `x / Σx`, method II `1 - x / Σx`; a term whose Σ is 0
///    contributes 0 to every sample. The command maximises `αH + βS + γD (+ ηG')`; ties go to
///    the smaller `|ω|`, then the larger `v`, then the larger `ω`.
/// 6. **No admissible sample:** `v` = the window's speed nearest to 0 (0 when the window allows
///    it) and `ω` = the window's edge toward the local goal (the window's `ω` nearest to 0 when
///    the goal is straight ahead or at the robot), reported as [`LocalOutcome::NoAdmissible`];
///    while the window does not allow `v = 0` yet, `ω` keeps the current curvature instead
///    (braking along the arc the previous cycle checked).
///
/// **Safe driving** (safenav switches, all off in the paper profile; issue 10): with
/// [`DwaParams::keep_margin`] each sample is also traced with the clearance margin added to the
/// contact threshold, with [`DwaParams::passive_safety`] it is checked for a safe braked stop
/// among the moving obstacles, and the command comes from the best non-empty preference class
/// ([`DwaCycle::tier`]: keeps the margin and can brake safely, then without the margin, then
/// reversing ([`DwaParams::reverse_only_to_escape`]; easing a reverse before holding it), then
/// not safe to brake from, then safe to brake from though it would meet a moving obstacle if
/// held, then a blind bet ([`DwaParams::brake_before_blind_bets`]: not safe to brake from, met
/// while braking, and no later braking safe either), then not safe to brake from and held it
/// may meet an obstacle turning back before the end of its sweep was seen), the scores
/// normalised over that class; where the best margin-keeping sample would stand still while a forward sample is
/// admissible without the margin, the margin is lowered by 1, 2, 4, ... mm and the cycle
/// re-evaluated (at most seven passes). With no class, the robot evades with the statically
/// admissible sample whose braked stop is met latest.
///
/// **Accuracy.** Every decision above is exact up to floating-point rounding, never optimistic:
/// static clearances are first bounded from below in O(1) (`clearance(cell) - |p - centre|`,
/// valid because clearance is 1-Lipschitz), and a bound `c` at pose k certifies every pose and step within arc length `c - threshold`
/// (the path advances `|v| dt` per step), so whole runs of steps are skipped. Where a bound cannot
/// decide a contact, eq 11 or the minimum of `D`, the clearance is computed exactly (a column
/// profile of the reachable window, O(columns within the cap)); a step's segment is searched
/// exactly only when its end values leave the decision open. Dynamic obstacles are handled the
/// same way in their own frame (the relative point moves at most `(|v| + |u|) dt` per step), with
/// exact square/disc-to-segment distances. `D` is exact.
///
/// **Cost.** Per sample, a handful of bound evaluations and exact queries where the trajectory
/// passes near an obstacle (worst case O(steps × columns)); the per-cycle index is O(cells of
/// the reachable window). After the first cycle on a map a cycle allocates nothing: sample,
/// trajectory and index buffers are reused, and the chosen trajectory is returned as a slice of
/// the planner's own buffer.
///
/// ```
/// use safenav::{ClearanceMap, Dwa, DwaParams, LocalOutcome, LocalPlanner, LocalRequest,
///     ObstacleView, OccupancyGrid, Point2, Pose2, RobotLimits, RobotState};
///
/// // An empty 4 m x 4 m room of 0.2 m cells; the robot at rest, goal 2 m ahead.
/// let grid = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
/// let clearance = ClearanceMap::new(&grid);
/// let view = ObstacleView::new(&grid, &clearance, &[]).unwrap();
/// let mut dwa = Dwa::new(RobotLimits::paper_simulation(), DwaParams::paper_simulation()).unwrap();
/// let request = LocalRequest {
///     state: RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.0, 0.0),
///     local_goal: Point2::new(3.0, 2.0),
///     view,
///     weights: None,
///     global_cost: None,
///     braking_room_m: Some(2.0),
///     dt_s: 0.1,
///     clearance_margin_m: None,
/// };
/// let c = dwa.command(&request).unwrap();
/// assert_eq!(c.outcome, LocalOutcome::Selected);
/// assert!(c.v_m_s > 0.0 && c.v_m_s <= 0.02 + 1e-12); // one period of 0.2 m/s² from rest
/// assert_eq!(dwa.predicted_trajectory().len(), dwa.steps() + 1);
/// ```
#[derive(Debug, Clone)]
pub struct Dwa {
    limits: RobotLimits,
    params: DwaParams,
    steps: usize,
    /// Most samples per axis (v, ω) any cycle may take: the buffers' size, computed once for
    /// `params.control_period_s`; a longer `dt_s` coarsens the resolution lattice to stay
    /// within it.
    max_axis: (usize, usize),
    v_samples: Vec<f64>,
    w_samples: Vec<f64>,
    records: Vec<SampleEvaluation>,
    /// Each record's class, one byte a record ([`score::class_byte`]), written by the
    /// evaluation.
    classes: Vec<u8>,
    scratch: Scratch,
    index: StaticIndex,
    trajectory: Vec<Pose2>,
    cycle: DwaCycle,
    /// The best bets of a cycle, checked for blind bets (reused: no allocation per cycle).
    bet_order: Vec<usize>,
}

impl Dwa {
    /// A planner for a robot with `limits`, after validating both and sizing every buffer for
    /// the worst-case window over `params.control_period_s`. A request with a longer `dt_s`
    /// (a wider window) never takes more samples than that: the resolution sampler coarsens
    /// its steps by the smallest whole factor that fits (count sampling does not depend on the
    /// period), so [`MAX_SAMPLES`] and [`MAX_TRAJECTORY_STEPS`] bound every cycle.
    pub fn new(limits: RobotLimits, params: DwaParams) -> Result<Self, LocalError> {
        limits.validate()?;
        params.validate()?;
        let steps = params.steps();
        let (nv, nw) = window::max_axis_samples(&limits, &params);
        let count = nv.saturating_mul(nw);
        if count > MAX_SAMPLES {
            return Err(LocalError::TooManySamples {
                count,
                max: MAX_SAMPLES,
            });
        }
        let work = count.saturating_mul(steps);
        if work > MAX_TRAJECTORY_STEPS {
            return Err(LocalError::TooMuchWork {
                samples: count,
                steps,
                work,
                max: MAX_TRAJECTORY_STEPS,
            });
        }
        Ok(Self {
            limits,
            params,
            steps,
            max_axis: (nv, nw),
            v_samples: Vec::with_capacity(nv),
            w_samples: Vec::with_capacity(nw),
            records: Vec::with_capacity(count),
            classes: Vec::with_capacity(count),
            scratch: Scratch::new(steps, nv, nw),
            index: StaticIndex::default(),
            trajectory: Vec::with_capacity(steps + 1),
            cycle: DwaCycle::default(),
            bet_order: Vec::with_capacity(BLIND_BET_CHECKS),
        })
    }

    /// The robot's limits.
    pub fn limits(&self) -> &RobotLimits {
        &self.limits
    }

    /// The parameters.
    pub fn params(&self) -> &DwaParams {
        &self.params
    }

    /// Prediction steps per trajectory.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The window, admissible count and chosen scores of the last cycle.
    pub fn last_cycle(&self) -> &DwaCycle {
        &self.cycle
    }

    /// The window one cycle samples: `V_m ∩ V_d` for `state` over `dt_s`, with the
    /// stop-at-goal cap when it is switched on and `braking_room_m` is given.
    pub fn window(
        &self,
        state: &RobotState,
        dt_s: f64,
        braking_room_m: Option<f64>,
    ) -> VelocityWindow {
        window::window(&self.limits, &self.params, state, dt_s, braking_room_m)
    }
}

impl LocalPlanner for Dwa {
    fn name(&self) -> &str {
        "dwa"
    }

    /// One DWA cycle (see [`Dwa`]): the command for the next `request.dt_s`, toward the local
    /// goal, among the obstacles of the view, weighted by the request's weights (else the
    /// configured ones), with the optional global term (`F(p)`, smaller is better, must be
    /// finite and >= 0) and the braking room for the stop-at-goal cap.
    ///
    /// Errors: non-finite state or goal, a negative or non-finite braking room, a `dt_s` that is
    /// not finite and > 0, invalid weights, or a global cost that returns NaN, an infinity or a
    /// negative value.
    fn command(&mut self, request: &LocalRequest<'_>) -> Result<LocalCommand, LocalError> {
        request.validate()?;
        let weights = request.weights.unwrap_or(self.params.weights);
        weights.validate()?;
        let state = &request.state;
        let window = self.window(state, request.dt_s, request.braking_room_m);
        window::sample(
            &self.params,
            self.max_axis,
            state,
            &window,
            &mut self.v_samples,
            &mut self.w_samples,
        );
        let start = state.pose.position();
        let mut cfg = EvalConfig::new(&self.limits, &self.params, self.steps, request.dt_s, start);
        cfg.set_heading_step(&self.params, &window);
        cfg.set_margin(
            &self.params,
            request
                .clearance_margin_m
                .unwrap_or(self.limits.clearance_margin_m),
        );
        let query = evaluate::prepare_query(
            &mut self.index,
            &request.view,
            &self.limits,
            &window,
            &mut cfg,
        );
        let pref = score::Preference {
            reverse_last: self.params.reverse_only_to_escape,
            reversing_at_m_s: state.v_m_s.min(0.0),
            passive: self.params.passive_safety
                && self.params.admissibility == Admissibility::BrakingArc,
        };
        // Keep the margin while the best sample keeping it drives on. Where it would stand or
        // only turn while a forward sample is admissible without the margin (a gap narrower
        // than the footprint plus two margins, or a corner the robot faces too closely), give
        // up a millimetre, then twice as much, and so on: the robot eases closer instead of
        // freezing, and a corner costs it millimetres, not the margin.
        let mut retries = 0;
        let (tier, admissible_count, choice) = loop {
            evaluate::evaluate_samples(
                &query,
                request,
                &cfg,
                &self.v_samples,
                &self.w_samples,
                &mut self.scratch,
                (pref, &mut self.records, &mut self.classes),
            )?;
            let mut tier = score::best_class(&self.classes);
            let frames = &self.scratch.headings;
            let heading =
                |i: usize, s: &SampleEvaluation| frames.heading(i, s.v_m_s, request.local_goal);
            let mut admissible_count = score::normalise(
                &mut self.records,
                &self.classes,
                &weights,
                request.global_cost.is_some(),
                tier,
                heading,
            );
            if tier == Some(4) && self.params.brake_before_blind_bets && pref.passive {
                // Only bets on driving on are left: the best with an exit, else braking safely
                // (class 5), else the best bet (all of the best few are blind: class 6).
                score::best_bets(&self.records, pref, BLIND_BET_CHECKS, &mut self.bet_order);
                let exit = evaluate::first_bet_with_exit(
                    request,
                    &cfg,
                    &mut self.scratch,
                    &mut self.records,
                    &self.bet_order,
                );
                // The blind bets found changed their records' class (4 to 6).
                score::classify(&self.records, pref, &mut self.classes);
                if exit.is_none() {
                    tier = if score::brakes_safely_if_met(&self.records, pref) {
                        let frames = &self.scratch.headings;
                        admissible_count = score::normalise(
                            &mut self.records,
                            &self.classes,
                            &weights,
                            request.global_cost.is_some(),
                            Some(5),
                            |i, s| frames.heading(i, s.v_m_s, request.local_goal),
                        );
                        Some(5)
                    } else {
                        Some(6)
                    };
                }
            }
            // Following a receding obstacle that may turn back: of the bets on driving on that
            // may meet its turn (class 7), the one met latest (the robot hangs back).
            let hang_back = following_receding(state, request.view.dynamic());
            let choice = score::choose(
                &self.records,
                &self.classes,
                pref,
                tier,
                cfg.strict_dynamic,
                hang_back,
                |s| approach_speed_m_s(state, request.view.dynamic(), request.dt_s, s),
            );
            let margin = cfg.static_margin();
            let stalls = match choice {
                Choice::Selected(i) => tier == Some(0) && self.records[i].v_m_s <= 0.0,
                _ => false,
            };
            if retries == MARGIN_RETRIES
                || margin <= 0.0
                || !stalls
                || !score::forward_without_margin(&self.records)
            {
                break (tier, admissible_count, choice);
            }
            // 1, 2, 4, ... mm: a millimetre where that frees the robot, all of it at a standstill.
            cfg.lower_margin(margin - MARGIN_STEP_M * f64::from(1u32 << retries));
            retries += 1;
        };
        let (v, w, outcome, scores) = match choice {
            Choice::Selected(i) => {
                let s = &self.records[i];
                // The passively safe class (tier 5) holds no admissible sample: every command
                // meets a moving obstacle, and the robot can still brake before it does. That
                // is an evasion, not an admissible choice (the outcome must not claim one).
                let outcome = if s.admissible {
                    LocalOutcome::Selected
                } else {
                    LocalOutcome::Evading
                };
                (s.v_m_s, s.omega_rad_s, outcome, Some(s.scores))
            }
            Choice::Evading(i) => {
                let s = &self.records[i];
                (s.v_m_s, s.omega_rad_s, LocalOutcome::Evading, None)
            }
            Choice::None => {
                let (v, w) = score::fallback(state, request.local_goal, &window);
                (v, w, LocalOutcome::NoAdmissible, None)
            }
        };
        evaluate::trace(
            state.pose,
            v,
            w,
            &cfg,
            &mut self.scratch.unit,
            &mut self.trajectory,
        );
        self.cycle = DwaCycle {
            window,
            admissible_count,
            scores,
            tier: matches!(choice, Choice::Selected(_))
                .then_some(tier)
                .flatten(),
        };
        Ok(LocalCommand {
            v_m_s: v,
            omega_rad_s: w,
            outcome,
        })
    }

    fn predicted_trajectory(&self) -> &[Pose2] {
        &self.trajectory
    }

    fn last_samples(&self) -> &[SampleEvaluation] {
        &self.records
    }
}

/// The speed (m/s) at which sample `s` drives the robot toward the nearest moving obstacle
/// there now (negative: away from it; 0 without one), along the heading it turns to over `dt_s`.
fn approach_speed_m_s(
    state: &RobotState,
    dynamic: &[DynamicObstacle],
    dt_s: f64,
    s: &SampleEvaluation,
) -> f64 {
    let p = state.pose.position();
    let nearest = dynamic
        .iter()
        .filter(|o| !o.hypothetical && o.appears_at_s == 0.0)
        .min_by(|a, b| a.position.distance(p).total_cmp(&b.position.distance(p)));
    let Some(o) = nearest else {
        return 0.0;
    };
    let d = o.position.distance(p);
    if d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    let yaw = state.pose.yaw + 0.5 * s.omega_rad_s * dt_s;
    s.v_m_s * (yaw.cos() * (o.position.x - p.x) + yaw.sin() * (o.position.y - p.y)) / d
}

/// True when the robot drives behind an obstacle that recedes ahead of it, roughly its way
/// (both within 45° of its heading), whose end of sweep ahead was never seen (it has a
/// hypothetical turn-back image).
fn following_receding(state: &RobotState, dynamic: &[DynamicObstacle]) -> bool {
    let p = state.pose.position();
    let (c, s) = (state.pose.yaw.cos(), state.pose.yaw.sin());
    let cos45 = std::f64::consts::FRAC_1_SQRT_2;
    dynamic.iter().filter(|o| o.hypothetical).any(|o| {
        // The image moves opposite to the obstacle.
        let (ux, uy) = (-o.velocity_m_s.x, -o.velocity_m_s.y);
        let speed = ux.hypot(uy);
        let (dx, dy) = (o.position.x - p.x, o.position.y - p.y);
        let dist = dx.hypot(dy);
        speed > 0.0
            && dist > 0.0
            && (dx * c + dy * s) > cos45 * dist
            && (ux * c + uy * s) > cos45 * speed
    })
}
