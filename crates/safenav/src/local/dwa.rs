//! The Dynamic Window Approach (eqs 8-16), with the fusion's global path term (eq 21), read as
//! DESIGN.md fixes it.
//!
//! The algorithm, its accuracy and its cost are documented on [`Dwa`].

use serde::{Deserialize, Serialize};

use crate::geometry::{Point2, Pose2, wrap_angle};
use crate::local::obstacles::{DynamicObstacle, StaticIndex, StaticQuery, fmax, fmin, norm};
use crate::local::robot::{RobotLimits, RobotState, VelocityWindow, non_negative, positive};
use crate::local::{LocalCommand, LocalError, LocalOutcome, LocalPlanner, LocalRequest};
use crate::profile::Profile;

/// The most velocity samples one cycle may evaluate.
pub const MAX_SAMPLES: usize = 100_000;
/// The most prediction steps a horizon may need.
pub const MAX_STEPS: usize = 10_000;
/// The most trajectory steps (samples x prediction steps) one cycle may trace: about 10-20 ms
/// at the measured 5-10 ns per step, already beyond a 0.1 s control period's comfort; the paper's
/// parameters trace 1 650, a 20 x 20 grid over 3 s 12 000.
pub const MAX_TRAJECTORY_STEPS: usize = 2_000_000;

/// How the velocity window is sampled (see [`Dwa`], step 2, for the exact lattice).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Sampling {
    /// Fixed resolutions (section 5.1: 0.01 m/s and 1°/s).
    Resolution {
        /// Linear velocity step (m/s, > 0).
        v_res_m_s: f64,
        /// Angular velocity step (rad/s, > 0).
        omega_res_rad_s: f64,
    },
    /// Fixed counts per axis, edges included (section 5.2: 10 and 20).
    Counts {
        /// Linear velocity samples (>= 1).
        v_samples: usize,
        /// Angular velocity samples (>= 1).
        omega_samples: usize,
    },
}

/// How eq 11's braking constraint is read (DESIGN.md, "DWA").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Admissibility {
    /// Paper: no contact along the whole trajectory, and eq 11 with `d` = the trajectory's
    /// clearance from the robot's surface.
    Literal,
    /// safenav: eq 11 with `d` = arc length before the first contact (Fox, Burgard & Thrun 1997).
    BrakingArc,
}

/// What the obstacle term `D` of eq 16 measures along a predicted trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ObstacleTerm {
    /// DESIGN.md's reading: the smallest clearance from the robot's surface over the predicted
    /// positions (0 once it touches), capped at `D_max`.
    Clearance,
    /// Fox, Burgard & Thrun 1997's `dist`: the arc length the robot can drive along the
    /// trajectory before its first contact, `D_max` when it never touches. A trajectory that
    /// merely passes near an obstacle is not penalised for it, so the robot no longer slows down
    /// whenever a wall enters its horizon.
    ArcToContact,
}

/// Evaluation weights (eqs 13 and 21).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// α, heading term H (paper: 0.3).
    pub heading: f64,
    /// β, velocity term S (paper: 0.1).
    pub velocity: f64,
    /// γ, obstacle term D (paper: 0.4).
    pub obstacle: f64,
    /// η, global path term G' (paper: 0.2); used only when a global cost is given.
    pub global: f64,
}

impl Weights {
    /// Section 5.1's initial weights: α 0.3, β 0.1, γ 0.4, η 0.2.
    pub fn paper() -> Self {
        Self {
            heading: 0.3,
            velocity: 0.1,
            obstacle: 0.4,
            global: 0.2,
        }
    }

    /// Checks that every weight is finite and >= 0, naming the first bad one.
    pub fn validate(&self) -> Result<(), LocalError> {
        non_negative("weights.heading", self.heading)?;
        non_negative("weights.velocity", self.velocity)?;
        non_negative("weights.obstacle", self.obstacle)?;
        non_negative("weights.global", self.global)
    }
}

impl Default for Weights {
    fn default() -> Self {
        Self::paper()
    }
}

/// DWA parameters. Profile-dependent switches: `admissibility`, `predict_dynamic_obstacles`,
/// `stop_at_goal` ([`DwaParams::with_profile`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DwaParams {
    /// Velocity sampling.
    pub sampling: Sampling,
    /// Prediction time step `Δt` of eq 8 (s, > 0). Paper: 0.1.
    pub dt_s: f64,
    /// Prediction horizon (s, > 0), rounded up to whole steps. Paper: 3.0.
    pub horizon_s: f64,
    /// Control period (s, > 0): the time over which the dynamic window (eq 10) is reachable.
    /// Paper simulation: 0.1 (= dt, the simulation step); ROS experiment: 0.2.
    pub control_period_s: f64,
    /// Weights used when a call does not pass its own.
    pub weights: Weights,
    /// `D_max` (m, > 0): the obstacle term saturates at this clearance. Default 1.0.
    pub obstacle_cap_m: f64,
    /// Eq 11's reading. Paper: [`Admissibility::Literal`]; safenav: [`Admissibility::BrakingArc`].
    pub admissibility: Admissibility,
    /// What `D` measures. Paper: [`ObstacleTerm::Clearance`]; safenav:
    /// [`ObstacleTerm::ArcToContact`].
    pub obstacle_term: ObstacleTerm,
    /// Move dynamic obstacles along their velocity while checking and scoring trajectories
    /// (safenav); otherwise they stay where they are now (paper).
    pub predict_dynamic_obstacles: bool,
    /// With [`Admissibility::BrakingArc`]: a trajectory that touches a *moving* obstacle within
    /// the horizon is not admissible, however early the robot could stop (safenav). Braking
    /// before a wall keeps the robot safe; braking before an obstacle that comes on does not.
    /// When this leaves no admissible sample and some sample touches a moving obstacle, the
    /// robot evades: the sample whose first contact comes latest is chosen
    /// ([`LocalOutcome::Evading`]).
    pub dynamic_contact_inadmissible: bool,
    /// Cap `|v| <= sqrt(2 v̇_b g)` when the caller passes the final goal distance `g`, so the robot
    /// can stop on the goal (safenav); ignored otherwise (paper).
    pub stop_at_goal: bool,
}

impl DwaParams {
    /// Section 5.1: resolutions 0.01 m/s and 1°/s, dt 0.1 s, horizon 3 s, control period 0.1 s,
    /// weights α 0.3 β 0.1 γ 0.4 η 0.2, `D_max` 1.0 m; switches of the default profile
    /// (safenav; use [`DwaParams::with_profile`] for the paper's).
    pub fn paper_simulation() -> Self {
        Self {
            sampling: Sampling::Resolution {
                v_res_m_s: 0.01,
                omega_res_rad_s: 1f64.to_radians(),
            },
            dt_s: 0.1,
            horizon_s: 3.0,
            control_period_s: 0.1,
            weights: Weights::paper(),
            obstacle_cap_m: 1.0,
            admissibility: Admissibility::BrakingArc,
            obstacle_term: ObstacleTerm::ArcToContact,
            predict_dynamic_obstacles: true,
            dynamic_contact_inadmissible: true,
            stop_at_goal: true,
        }
        .with_profile(Profile::default())
    }

    /// Section 5.2: 10 linear and 20 angular samples, control period 0.2 s. The paper gives no
    /// prediction step or horizon for it: we keep section 5.1's dt 0.1 s and 3 s. Weights and
    /// `D_max` as [`DwaParams::paper_simulation`]; switches of the default profile.
    pub fn paper_ros_experiment() -> Self {
        Self {
            sampling: Sampling::Counts {
                v_samples: 10,
                omega_samples: 20,
            },
            control_period_s: 0.2,
            ..Self::paper_simulation()
        }
    }

    /// These parameters with every profile-dependent switch set for `profile`.
    pub fn with_profile(mut self, profile: Profile) -> Self {
        let safenav = profile == Profile::Safenav;
        self.admissibility = if safenav {
            Admissibility::BrakingArc
        } else {
            Admissibility::Literal
        };
        self.obstacle_term = if safenav {
            ObstacleTerm::ArcToContact
        } else {
            ObstacleTerm::Clearance
        };
        self.predict_dynamic_obstacles = safenav;
        self.dynamic_contact_inadmissible = safenav;
        self.stop_at_goal = safenav;
        self
    }

    /// Prediction steps: `ceil(horizon / dt)` (a relative 1e-9 of slack absorbs rounding).
    pub fn steps(&self) -> usize {
        let n = (self.horizon_s / self.dt_s * (1.0 - 1e-9)).ceil();
        if n.is_finite() && n >= 1.0 {
            n.min(usize::MAX as f64) as usize
        } else {
            1
        }
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), LocalError> {
        match self.sampling {
            Sampling::Resolution {
                v_res_m_s,
                omega_res_rad_s,
            } => {
                positive("sampling.v_res_m_s", v_res_m_s)?;
                positive("sampling.omega_res_rad_s", omega_res_rad_s)?;
            }
            Sampling::Counts {
                v_samples,
                omega_samples,
            } => {
                for (name, n) in [
                    ("sampling.v_samples", v_samples),
                    ("sampling.omega_samples", omega_samples),
                ] {
                    if n == 0 {
                        return Err(LocalError::InvalidParameter {
                            name,
                            value: 0.0,
                            reason: "must be >= 1",
                        });
                    }
                }
            }
        }
        positive("dt_s", self.dt_s)?;
        positive("horizon_s", self.horizon_s)?;
        positive("control_period_s", self.control_period_s)?;
        positive("obstacle_cap_m", self.obstacle_cap_m)?;
        self.weights.validate()?;
        let steps = self.steps();
        if steps > MAX_STEPS {
            return Err(LocalError::TooManySteps {
                steps,
                max: MAX_STEPS,
            });
        }
        Ok(())
    }
}

impl Default for DwaParams {
    fn default() -> Self {
        Self::paper_simulation()
    }
}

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
    /// Heading H (raw: rad in `[0, π]`).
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
    /// Index of the first prediction step (segment from pose k to pose k + 1) on which the
    /// robot's disc touches an obstacle; with [`Admissibility::Literal`], on which the clearance
    /// falls below `radius + eq 11's margin`. `None` when none does.
    pub first_contact_step: Option<usize>,
    /// That first contact is with a moving obstacle.
    pub dynamic_contact: bool,
    /// Admissible when moving obstacles are left out (only these samples may evade).
    pub static_admissible: bool,
    /// Scores (raw terms for every sample; normalised terms and total for admissible ones, else
    /// 0).
    pub scores: SampleScores,
}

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
}

/// Per-trajectory scratch, sized `steps + 1`.
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// Per ω: the unit path `U_k = Σ_{j<k} (cos θ_j, sin θ_j)`, so that the pose k of a sample
    /// is `p0 + v dt U_k` (eq 8 summed).
    unit: Vec<Point2>,
    /// Time of each pose at which dynamic obstacles are placed: `k dt`, or 0 when they are not
    /// predicted.
    times: Vec<f64>,
    exact: Vec<f64>,
}

/// Constants of one cycle's trajectory evaluation.
#[derive(Debug, Clone, Copy)]
struct EvalConfig {
    radius: f64,
    decel: f64,
    angular_decel: f64,
    obstacle_cap: f64,
    admissibility: Admissibility,
    obstacle_term: ObstacleTerm,
    predict_dynamic: bool,
    strict_dynamic: bool,
    /// The control period (s): a command is held this long before braking can start.
    period: f64,
    dt: f64,
    steps: usize,
    /// The robot's position: where every trajectory starts.
    start: Point2,
    /// Exact clearance of `start` (m), capped at the cycle's largest cap.
    start_clearance: f64,
}

impl EvalConfig {
    /// Braking-arc admissibility for a first contact after arc length `d` (known to the start
    /// of the step that touches): the command is held for one control period, then the robot
    /// brakes, and the next cycle knows the contact only to its own step, so it must stop
    /// within `d` after driving `|v| (T + Δt)`: `|v| (T + Δt) + v² / 2v̇_b <= d` (Fox et al.'s
    /// `v <= sqrt(2 d v̇_b)` plus the period and step they leave out; without them a robot
    /// creeping toward a wall reached a state from which no admissible command was left), and
    /// eq 11's `ω² <= 2 d ω̇_b`.
    fn brakes_within(&self, v: f64, w: f64, d: f64) -> bool {
        v.abs() * (self.period + self.dt) + v * v / (2.0 * self.decel) <= d
            && w * w <= 2.0 * d * self.angular_decel
    }

    /// Contact threshold on the centre path's clearance for `(v, ω)`.
    fn threshold(&self, v: f64, w: f64) -> f64 {
        match self.admissibility {
            Admissibility::Literal => {
                self.radius + (v * v / (2.0 * self.decel)).max(w * w / (2.0 * self.angular_decel))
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
    obstacle_m: f64,
}

/// The Dynamic Window Approach local planner (eqs 8-16, with eq 21's global term), read as
/// DESIGN.md fixes it. Holds its buffers across cycles.
///
/// One cycle ([`Dwa::command`]):
/// 1. **Window.** `V_m ∩ V_d` (eqs 9-10, [`RobotLimits::reachable_window`]) over one control
///    period; with the stop-at-goal switch and a final goal distance `g`, also `|v| <=
///    sqrt(2 v̇_b g)` (when that leaves nothing, the window's speed nearest to it: hardest braking).
/// 2. **Samples.** [`Sampling::Resolution`]: on each axis, the window's two edges plus the lattice
///    `current + k · res` strictly inside the window (so the current velocity and its neighbours
///    at the resolution are always sampled; lattice points within `res · 1e-6` of an edge are
///    merged into it). [`Sampling::Counts`]: `n` evenly spaced values from edge to edge (both
///    included; `n = 1` samples the current velocity clamped into the window). Samples are the
///    product `v × ω`, each axis ascending.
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
///    goal; `H = π` when the end is on the goal), method I; velocity `S = |v|`, method I;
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
    scratch: Scratch,
    index: StaticIndex,
    trajectory: Vec<Pose2>,
    cycle: DwaCycle,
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
        let (nv, nw) = max_axis_samples(&limits, &params);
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
            scratch: Scratch {
                unit: vec![Point2::default(); steps + 1],
                times: vec![0.0; steps + 1],
                exact: vec![0.0; steps + 1],
            },
            index: StaticIndex::default(),
            trajectory: Vec::with_capacity(steps + 1),
            cycle: DwaCycle::default(),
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
        let mut w = self.limits.reachable_window(state, dt_s);
        if let (true, Some(g)) = (self.params.stop_at_goal, braking_room_m) {
            let cap = (2.0 * self.limits.linear_decel_m_s2 * g.max(0.0)).sqrt();
            let lo = w.v_min_m_s.max(-cap);
            let hi = w.v_max_m_s.min(cap);
            if lo <= hi {
                w.v_min_m_s = lo;
                w.v_max_m_s = hi;
            } else {
                // Nothing under the cap is reachable: brake as hard as possible.
                let v = if w.v_min_m_s > cap {
                    w.v_min_m_s
                } else {
                    w.v_max_m_s
                };
                w.v_min_m_s = v;
                w.v_max_m_s = v;
            }
        }
        w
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
        let local_goal = request.local_goal;
        let view = &request.view;
        let global_cost = request.global_cost;
        let window = self.window(state, request.dt_s, request.braking_room_m);
        let Dwa {
            limits,
            params,
            steps,
            max_axis,
            v_samples,
            w_samples,
            records,
            scratch,
            index,
            trajectory,
            cycle,
        } = self;
        let steps = *steps;
        let (v_axis, w_axis) = axis_specs(params);
        sample_axis(
            window.v_min_m_s,
            window.v_max_m_s,
            state.v_m_s,
            v_axis,
            max_axis.0,
            v_samples,
        );
        sample_axis(
            window.omega_min_rad_s,
            window.omega_max_rad_s,
            state.omega_rad_s,
            w_axis,
            max_axis.1,
            w_samples,
        );
        let p0 = state.pose.position();
        let mut cfg = EvalConfig {
            radius: limits.radius_m,
            decel: limits.linear_decel_m_s2,
            angular_decel: limits.angular_accel_rad_s2,
            obstacle_cap: params.obstacle_cap_m,
            admissibility: params.admissibility,
            obstacle_term: params.obstacle_term,
            predict_dynamic: params.predict_dynamic_obstacles,
            strict_dynamic: params.dynamic_contact_inadmissible,
            period: request.dt_s,
            dt: params.dt_s,
            steps,
            start: p0,
            start_clearance: 0.0,
        };

        // The static index covers every cell an exact query of this cycle can reach.
        let r = view.clearance_map().resolution_m();
        let v_abs = window.v_min_m_s.abs().max(window.v_max_m_s.abs());
        let w_abs = window
            .omega_min_rad_s
            .abs()
            .max(window.omega_max_rad_s.abs());
        let half = query_reach(&cfg, v_abs, w_abs) + r;
        let lim_half = query_reach(
            &cfg,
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
        let query = index.prepare(view, p0, half);
        let dynamic = view.dynamic();
        cfg.start_clearance = query.exact(p0, largest_cap(&cfg, v_abs, w_abs));

        for (k, t) in scratch.times.iter_mut().enumerate() {
            *t = if cfg.predict_dynamic {
                k as f64 * cfg.dt
            } else {
                0.0
            };
        }
        records.clear();
        for &w in w_samples.iter() {
            unit_path(state.pose.yaw, w, cfg.dt, &mut scratch.unit);
            let yaw_end = state.pose.yaw + w * cfg.dt * steps as f64;
            for &v in v_samples.iter() {
                let e = evaluate(&query, dynamic, scratch, &cfg, v, w);
                let end = pose_point(p0, v * cfg.dt, scratch.unit[steps]);
                let mut raw = ScoreTerms {
                    heading: heading_score(end, yaw_end, local_goal),
                    velocity: v.abs(),
                    obstacle: e.obstacle_m,
                    global: 0.0,
                };
                if e.admissible
                    && let Some(f) = global_cost
                {
                    let g = f(end);
                    if !(g.is_finite() && g >= 0.0) {
                        return Err(LocalError::InvalidGlobalCost { at: end, value: g });
                    }
                    raw.global = g;
                }
                records.push(SampleEvaluation {
                    v_m_s: v,
                    omega_rad_s: w,
                    admissible: e.admissible,
                    first_contact_step: e.first_contact_step,
                    dynamic_contact: e.dynamic_contact,
                    static_admissible: e.static_admissible,
                    scores: SampleScores {
                        raw,
                        ..SampleScores::default()
                    },
                });
            }
        }

        // Normalise across the admissible set and choose.
        let mut sums = ScoreTerms::default();
        let mut admissible_count = 0;
        for s in records.iter().filter(|s| s.admissible) {
            admissible_count += 1;
            sums.heading += s.scores.raw.heading;
            sums.velocity += s.scores.raw.velocity;
            sums.obstacle += s.scores.raw.obstacle;
            sums.global += s.scores.raw.global;
        }
        let mut best: Option<usize> = None;
        for i in 0..records.len() {
            let s = &mut records[i];
            if !s.admissible {
                continue;
            }
            let raw = s.scores.raw;
            let n = ScoreTerms {
                heading: normalise_method_i(raw.heading, sums.heading),
                velocity: normalise_method_i(raw.velocity, sums.velocity),
                obstacle: normalise_method_i(raw.obstacle, sums.obstacle),
                global: if global_cost.is_some() {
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
            if best.is_none_or(|b| better(&records[i], &records[b])) {
                best = Some(i);
            }
        }

        // Evasion: every sample touches something and some touch a moving obstacle; take the
        // one whose first contact comes latest (ties as `better`).
        let evading = if best.is_none() && cfg.strict_dynamic {
            let mut pick: Option<usize> = None;
            for (i, s) in records.iter().enumerate() {
                if !(s.dynamic_contact && s.static_admissible) {
                    continue;
                }
                let later = |a: &SampleEvaluation, b: &SampleEvaluation| {
                    let (ka, kb) = (a.first_contact_step, b.first_contact_step);
                    if ka != kb { ka > kb } else { better(a, b) }
                };
                if pick.is_none_or(|p| later(s, &records[p])) {
                    pick = Some(i);
                }
            }
            pick
        } else {
            None
        };
        let (v, w, outcome, scores) = match (best, evading) {
            (Some(i), _) => {
                let s = records[i];
                (
                    s.v_m_s,
                    s.omega_rad_s,
                    LocalOutcome::Selected,
                    Some(s.scores),
                )
            }
            (None, Some(i)) => {
                let s = records[i];
                (s.v_m_s, s.omega_rad_s, LocalOutcome::Evading, None)
            }
            (None, None) => {
                let (v, w) = fallback(state, local_goal, &window);
                (v, w, LocalOutcome::NoAdmissible, None)
            }
        };
        unit_path(state.pose.yaw, w, cfg.dt, &mut scratch.unit);
        trajectory.clear();
        let mut yaw = state.pose.yaw;
        for (k, u) in scratch.unit.iter().enumerate() {
            let p = pose_point(p0, v * cfg.dt, *u);
            trajectory.push(Pose2::new(p.x, p.y, wrap_angle(yaw)));
            if k < steps {
                yaw += w * cfg.dt;
            }
        }
        *cycle = DwaCycle {
            window,
            admissible_count,
            scores,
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
    (cfg.obstacle_cap + cfg.radius)
        .max(cfg.threshold(v_abs, w_abs) + (CERTIFY_STEPS * v_abs * cfg.dt).max(1e-3))
}

/// One axis of the sampling.
#[derive(Debug, Clone, Copy)]
enum AxisSpec {
    Resolution(f64),
    Count(usize),
}

fn axis_specs(params: &DwaParams) -> (AxisSpec, AxisSpec) {
    match params.sampling {
        Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } => (
            AxisSpec::Resolution(v_res_m_s),
            AxisSpec::Resolution(omega_res_rad_s),
        ),
        Sampling::Counts {
            v_samples,
            omega_samples,
        } => (AxisSpec::Count(v_samples), AxisSpec::Count(omega_samples)),
    }
}

/// Worst-case samples per axis for any state inside the limits (buffers are sized for it).
fn max_axis_samples(limits: &RobotLimits, params: &DwaParams) -> (usize, usize) {
    let t = params.control_period_s;
    let a = limits.linear_accel_m_s2.max(limits.linear_decel_m_s2);
    let v_width = (limits.max_speed_m_s - limits.min_speed_m_s).min(2.0 * a * t);
    let w_width = (2.0 * limits.max_angular_speed_rad_s).min(2.0 * limits.angular_accel_rad_s2 * t);
    let by_res = |width: f64, res: f64| {
        let n = (width / res).floor() + 3.0;
        if n.is_finite() && n < usize::MAX as f64 {
            n as usize
        } else {
            usize::MAX
        }
    };
    match params.sampling {
        Sampling::Resolution {
            v_res_m_s,
            omega_res_rad_s,
        } => (by_res(v_width, v_res_m_s), by_res(w_width, omega_res_rad_s)),
        Sampling::Counts {
            v_samples,
            omega_samples,
        } => (v_samples, omega_samples),
    }
}

/// Fills `out` with the samples of `[lo, hi]` ([`Dwa`], step 2), ascending, at most `max_count`
/// of them.
fn sample_axis(
    lo: f64,
    hi: f64,
    current: f64,
    spec: AxisSpec,
    max_count: usize,
    out: &mut Vec<f64>,
) {
    out.clear();
    if hi <= lo {
        out.push(lo);
        return;
    }
    match spec {
        AxisSpec::Count(n) => {
            if n <= 1 {
                out.push(current.clamp(lo, hi));
            } else {
                for i in 0..n {
                    let x = if i + 1 == n {
                        hi
                    } else {
                        lo + (hi - lo) * i as f64 / (n - 1) as f64
                    };
                    out.push(x);
                }
            }
        }
        AxisSpec::Resolution(res) => {
            // Room for the edges plus the lattice; never more than the buffer was sized for.
            let room = max_count.max(3) - 2;
            let res = coarsened(res, hi - lo, room);
            let eps = res * 1e-6;
            out.push(lo);
            let k0 = ((lo - current) / res).ceil();
            let k1 = ((hi - current) / res).floor();
            let (base, first, count) = if k0.is_finite() && k1.is_finite() && k1 - k0 < room as f64
            {
                (current, k0, (k1 - k0 + 1.0).max(0.0) as usize)
            } else {
                // Degenerate (the current velocity far outside the window): lattice from lo.
                (lo, 1.0, (((hi - lo) / res).floor() as usize).min(room))
            };
            for i in 0..count {
                let x = base + (first + i as f64) * res;
                let last = out.last().copied().unwrap_or(lo);
                if x - last > eps && hi - x > eps {
                    out.push(x);
                }
            }
            out.push(hi);
        }
    }
}

/// `res`, or the smallest whole multiple of it whose lattice over a window `width` wide fits in
/// `room` points: a caller's period longer than the one the buffers were sized for widens the
/// window, and the sampling coarsens rather than exceed the planner's bound on work.
fn coarsened(res: f64, width: f64, room: usize) -> f64 {
    let need = (width / res).floor() + 1.0;
    if need.is_finite() && need > room as f64 {
        res * (need / room as f64).ceil()
    } else {
        res
    }
}

/// The unit path of eq 8 for `ω`: `U_0 = 0`, `U_{k+1} = U_k + (cos θ_k, sin θ_k)` with
/// `θ_k = yaw + k ω dt`, the directions by exact rotation (one `sin_cos` per ω).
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

/// Position k of a sample: `p0 + (v dt) U_k`.
#[inline]
fn pose_point(p0: Point2, step_m: f64, u: Point2) -> Point2 {
    Point2::new(p0.x + step_m * u.x, p0.y + step_m * u.y)
}

/// Heading term `π - |wrap(φ - θ_end)|`; π when the end is on the goal.
fn heading_score(end: Point2, yaw_end: f64, goal: Point2) -> f64 {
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
fn fallback(state: &RobotState, goal: Point2, window: &VelocityWindow) -> (f64, f64) {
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

/// Whole steps of length `step` that fit in `free` (m), rounded down with a relative margin so
/// that rounding never certifies one step too many; 0 when `step` is 0.
#[inline]
fn steps_within(free: f64, step: f64) -> usize {
    if step > 0.0 && free > 0.0 {
        // Positive, so truncation is floor (and avoids a libm call without SSE4.1).
        let m = free / step * (1.0 - 1e-12);
        if m < 1e9 {
            m as i64 as usize
        } else {
            1_000_000_000
        }
    } else {
        0
    }
}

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

/// Admissibility and obstacle term of the trajectory of `(v, ω)` from `p0` (unit path in
/// `sc.unit`).
///
/// Bounds are traced along the path: a point whose clearance is at least `c` certifies every
/// point within arc length `c - threshold` as clear (the path is 1-Lipschitz in arc length and
/// clearance is 1-Lipschitz in space), so whole runs of steps are skipped on one bound, and exact
/// values are computed only where a bound cannot decide.
fn evaluate(
    q: &StaticQuery<'_>,
    dynamic: &[DynamicObstacle],
    sc: &mut Scratch,
    cfg: &EvalConfig,
    v: f64,
    w: f64,
) -> Evaluated {
    let n = cfg.steps;
    let (p0, start_clearance) = (cfg.start, cfg.start_clearance);
    let len = v.abs() * cfg.dt;
    let thr = cfg.threshold(v, w);
    // Exact values are computed up to this cap (a cached value equal to it means "at least"):
    // enough to decide a step and to certify the next few, small enough to keep the search short.
    let cap = thr + (CERTIFY_STEPS * len).max(1e-3);
    let Scratch {
        unit, times, exact, ..
    } = sc;
    let step_m = v * cfg.dt;
    let unit = &unit[..=n];
    let pt = |k: usize| pose_point(p0, step_m, unit[k]);
    exact[..=n].fill(-1.0);
    // Every trajectory starts at the robot: its clearance is computed once per cycle.
    exact[0] = fmin(start_clearance, cap);
    let exact_at = |k: usize, exact: &mut [f64]| {
        if exact[k] < 0.0 {
            exact[k] = q.exact(pt(k), cap);
        }
        exact[k]
    };

    // Static contact: the first step whose segment comes closer than the threshold.
    let mut contact = None;
    let mut k = 0;
    while k < n {
        let bound = fmax(exact[k], q.lower_bound(pt(k)));
        let skip = steps_within(bound - thr, len);
        if skip > 0 {
            k += skip;
            continue;
        }
        if len == 0.0 && bound >= thr {
            break; // the robot turns on the spot: the footprint does not change
        }
        let e0 = exact_at(k, exact);
        if e0 < thr {
            contact = Some(k);
            break;
        }
        let skip = steps_within(e0 - thr, len);
        if skip > 0 {
            k += skip;
            continue;
        }
        if len == 0.0 {
            break;
        }
        let e1 = exact_at(k + 1, exact);
        if e1 < thr || (0.5 * (e0 + e1 - len) < thr && q.segment_exact(pt(k), pt(k + 1), thr) < thr)
        {
            contact = Some(k);
            break;
        }
        k += 1;
    }

    // Dynamic obstacles, one at a time, only on the steps before the contact found so far. The
    // point relative to the obstacle moves at most `len + |u| dt` per step.
    let static_contact = contact;
    let mut limit = contact.unwrap_or(n);
    let mut dynamic_contact = false;
    for o in dynamic {
        let rel_step = len
            + if cfg.predict_dynamic {
                norm(o.velocity_m_s.x, o.velocity_m_s.y) * cfg.dt
            } else {
                0.0
            };
        let circ = o.shape.circumradius();
        // A predicted future obstacle counts from the step during which it appears.
        let mut k = match first_step_existing(o, times, n) {
            Some(k) => k,
            None => continue,
        };
        while k < limit {
            let ra = o.relative(pt(k), times[k]);
            let bound = norm(ra.x, ra.y) - circ;
            let skip = steps_within(bound - thr, rel_step);
            if skip > 0 {
                k += skip;
                continue;
            }
            let rb = o.relative(pt(k + 1), times[k + 1]);
            if o.shape.segment_within(ra, rb, thr) {
                contact = Some(k);
                limit = k;
                dynamic_contact = true;
                break;
            }
            k += 1;
        }
    }

    let static_admissible = match (cfg.admissibility, static_contact) {
        (_, None) => true,
        (Admissibility::Literal, Some(_)) => false,
        (Admissibility::BrakingArc, Some(k)) => cfg.brakes_within(v, w, k as f64 * len),
    };
    match (cfg.admissibility, contact) {
        (Admissibility::Literal, Some(_)) => Evaluated {
            admissible: false,
            dynamic_contact,
            static_admissible,
            first_contact_step: contact,
            obstacle_m: 0.0,
        },
        (Admissibility::BrakingArc, Some(k)) => {
            let d = k as f64 * len;
            Evaluated {
                admissible: cfg.brakes_within(v, w, d) && !(dynamic_contact && cfg.strict_dynamic),
                dynamic_contact,
                static_admissible,
                first_contact_step: contact,
                obstacle_m: match cfg.obstacle_term {
                    ObstacleTerm::Clearance => 0.0,
                    ObstacleTerm::ArcToContact => d.min(cfg.obstacle_cap),
                },
            }
        }
        (_, None) if cfg.obstacle_term == ObstacleTerm::ArcToContact => Evaluated {
            admissible: true,
            dynamic_contact: false,
            static_admissible: true,
            first_contact_step: None,
            obstacle_m: cfg.obstacle_cap,
        },
        (_, None) => {
            // D: the smallest clearance over the predicted positions, capped. The start is one
            // of them, so its clearance bounds the minimum from the outset.
            let mut best = fmin(cfg.obstacle_cap + cfg.radius, start_clearance);
            for o in dynamic {
                let rel_step = len
                    + if cfg.predict_dynamic {
                        norm(o.velocity_m_s.x, o.velocity_m_s.y) * cfg.dt
                    } else {
                        0.0
                    };
                let circ = o.shape.circumradius();
                let mut k = match first_step_existing(o, times, n) {
                    Some(k) => k + usize::from(!o.exists_at(times[k])),
                    None => continue,
                };
                while k <= n {
                    let rel = o.relative(pt(k), times[k]);
                    let bound = norm(rel.x, rel.y) - circ;
                    if bound >= best {
                        if rel_step == 0.0 {
                            break;
                        }
                        k += steps_within(bound - best, rel_step) + 1;
                        continue;
                    }
                    best = fmin(best, o.shape.distance_to_point(rel));
                    k += 1;
                }
            }
            if len > 0.0 {
                let mut k = 1;
                while k <= n {
                    // A cached value is usable when exact (below its cap) or capped above best.
                    let cached = exact[k];
                    let usable = cached >= 0.0 && (cached < cap || cap >= best);
                    let bound = if usable {
                        cached
                    } else {
                        fmax(cached, q.lower_bound(pt(k)))
                    };
                    if bound >= best {
                        k += steps_within(bound - best, len) + 1;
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
            Evaluated {
                admissible: true,
                dynamic_contact: false,
                static_admissible: true,
                first_contact_step: None,
                obstacle_m: (best - cfg.radius).clamp(0.0, cfg.obstacle_cap),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::ClearanceMap;
    use crate::grid::OccupancyGrid;
    use crate::local::obstacles::ObstacleView;
    use crate::profile::Profile;

    #[test]
    fn method_i_and_ii_by_hand() {
        // Three samples 1, 2, 5: Σ = 8.
        let xs = [1.0, 2.0, 5.0];
        let sum: f64 = xs.iter().sum();
        let i: Vec<f64> = xs.iter().map(|&x| normalise_method_i(x, sum)).collect();
        let ii: Vec<f64> = xs.iter().map(|&x| normalise_method_ii(x, sum)).collect();
        for (got, want) in i.iter().zip([0.125, 0.25, 0.625]) {
            assert!((got - want).abs() < 1e-15);
        }
        for (got, want) in ii.iter().zip([0.875, 0.75, 0.375]) {
            assert!((got - want).abs() < 1e-15);
        }
        // Two samples 3, 1: Σ = 4.
        assert_eq!(normalise_method_i(3.0, 4.0), 0.75);
        assert_eq!(normalise_method_ii(3.0, 4.0), 0.25);
        // Σ = 0: the term contributes 0, not NaN.
        assert_eq!(normalise_method_i(0.0, 0.0), 0.0);
        assert_eq!(normalise_method_ii(0.0, 0.0), 0.0);
    }

    #[test]
    fn resolution_sampling_includes_edges_and_current() {
        let mut out = Vec::with_capacity(16);
        sample_axis(0.48, 0.52, 0.5, AxisSpec::Resolution(0.01), 16, &mut out);
        assert_eq!(out.len(), 5);
        for (got, want) in out.iter().zip([0.48, 0.49, 0.5, 0.51, 0.52]) {
            assert!((got - want).abs() < 1e-12, "{out:?}");
        }
        assert!(out.contains(&0.5));
        // Off-lattice edge: both edges and the lattice around the current value.
        sample_axis(0.0, 0.033, 0.013, AxisSpec::Resolution(0.01), 16, &mut out);
        let want = [0.0, 0.003, 0.013, 0.023, 0.033];
        assert_eq!(out.len(), want.len(), "{out:?}");
        for (got, want) in out.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{out:?}");
        }
        sample_axis(0.0, 0.6, 0.3, AxisSpec::Count(4), 16, &mut out);
        assert_eq!(out.len(), 4);
        for (got, want) in out.iter().zip([0.0, 0.2, 0.4, 0.6]) {
            assert!((got - want).abs() < 1e-12, "{out:?}");
        }
        assert_eq!((out[0], out[3]), (0.0, 0.6));
        sample_axis(0.2, 0.2, 0.3, AxisSpec::Count(4), 16, &mut out);
        assert_eq!(out, vec![0.2]);
    }

    /// A 20 x 20 map of 0.2 m cells (4 m x 4 m) with column `wall_x` occupied on rows 5..15.
    fn room(wall_x: Option<usize>) -> (OccupancyGrid, ClearanceMap) {
        let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
        if let Some(x) = wall_x {
            for y in 5..15 {
                g.set(
                    crate::grid::Cell::new(x, y),
                    crate::grid::CellState::Occupied,
                )
                .unwrap();
            }
        }
        let c = ClearanceMap::new(&g);
        (g, c)
    }

    /// One cycle through the trait, at the configured control period.
    fn ask(
        dwa: &mut Dwa,
        state: &RobotState,
        local_goal: Point2,
        view: &ObstacleView<'_>,
        weights: Weights,
        global_cost: Option<&dyn Fn(Point2) -> f64>,
        braking_room_m: Option<f64>,
    ) -> Result<LocalCommand, LocalError> {
        let dt_s = dwa.params().control_period_s;
        dwa.command(&LocalRequest {
            state: *state,
            local_goal,
            view: *view,
            weights: Some(weights),
            global_cost,
            braking_room_m,
            dt_s,
        })
    }

    fn sample(dwa: &Dwa, v: f64, w: f64) -> SampleEvaluation {
        *dwa.last_samples()
            .iter()
            .find(|s| (s.v_m_s - v).abs() < 1e-9 && (s.omega_rad_s - w).abs() < 1e-9)
            .expect("sample")
    }

    #[test]
    fn paper_wall_within_braking_distance_rejects_straight_ahead() {
        // Wall face at x = 2.0; robot centre at x = 1.45: its surface is 0.5 m from the wall,
        // less than the 0.625 m braking distance from 0.5 m/s at 0.2 m/s².
        let (g, c) = room(Some(10));
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let params = DwaParams::paper_simulation().with_profile(Profile::Paper);
        let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
        let s = RobotState::new(Pose2::new(1.45, 2.0, 0.0), 0.5, 0.0);
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        let (count, outcome) = (dwa.last_cycle().admissible_count, d.outcome);
        let straight = sample(&dwa, 0.5, 0.0);
        assert!(!straight.admissible);
        assert!(straight.first_contact_step.is_some());
        // Nothing at this speed can satisfy eq 11 this close to the wall, whatever it turns.
        assert_eq!(count, 0);
        assert_eq!(outcome, LocalOutcome::NoAdmissible);
        // Far from the wall (surface 1.45 m away, but the trajectory still ends 0.5 m from it):
        // the straight sample is still refused by the literal reading, since the trajectory's
        // clearance, not the start's, enters eq 11.
        let s = RobotState::new(Pose2::new(0.5, 2.0, 0.0), 0.5, 0.0);
        ask(
            &mut dwa,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert!(!sample(&dwa, 0.5, 0.0).admissible);
        // With no wall the same sample is admissible.
        let (g, c) = room(None);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.3, 0.0);
        ask(
            &mut dwa,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert!(sample(&dwa, 0.3, 0.0).admissible);
    }

    #[test]
    fn safenav_late_touch_is_admissible_with_zero_obstacle_score() {
        // Robot centre 0.98 m from the wall face at 0.5 m/s: the disc (0.05 m) touches during
        // step 18 (x from 1.92 to 1.97), after 0.9 m of arc; sqrt(2 · 0.9 · 0.2) = 0.6 >= 0.5.
        let (g, c) = room(Some(10));
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let mut dwa = Dwa::new(
            RobotLimits::paper_simulation(),
            DwaParams::paper_simulation().with_profile(Profile::Safenav),
        )
        .unwrap();
        let s = RobotState::new(Pose2::new(1.02, 2.0, 0.0), 0.5, 0.0);
        ask(
            &mut dwa,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        let straight = sample(&dwa, 0.5, 0.0);
        assert!(straight.admissible);
        assert_eq!(straight.first_contact_step, Some(18));
        // Safenav's D: the arc length before the first contact, 18 steps of 0.05 m.
        assert!((straight.scores.raw.obstacle - 0.9).abs() < 1e-9);
        // DESIGN's clearance reading of D scores the touching trajectory 0.
        let mut clearance_params = DwaParams::paper_simulation().with_profile(Profile::Safenav);
        clearance_params.obstacle_term = ObstacleTerm::Clearance;
        let mut by_clearance = Dwa::new(RobotLimits::paper_simulation(), clearance_params).unwrap();
        ask(
            &mut by_clearance,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert_eq!(sample(&by_clearance, 0.5, 0.0).scores.raw.obstacle, 0.0);
        // Closer in, the same speed cannot stop in time: 0.5 m of arc allows only 0.447 m/s.
        let s = RobotState::new(Pose2::new(1.45, 2.0, 0.0), 0.5, 0.0);
        ask(
            &mut dwa,
            &s,
            Point2::new(3.5, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert!(!sample(&dwa, 0.5, 0.0).admissible);
    }

    #[test]
    fn no_admissible_stops_and_turns_toward_the_goal() {
        // The disc already overlaps the wall (centre 0.03 m from it): every trajectory touches.
        let (g, c) = room(Some(10));
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let params = DwaParams::paper_simulation().with_profile(Profile::Paper);
        let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
        let s = RobotState::new(Pose2::new(1.97, 2.0, 0.0), 0.01, 0.0);
        let steps = dwa.steps();
        // Goal to the left (+90°): turn counter-clockwise at the window's largest ω.
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(1.97, 3.5),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert_eq!(d.outcome, LocalOutcome::NoAdmissible);
        assert_eq!(dwa.last_cycle().admissible_count, 0);
        assert_eq!(d.v_m_s, 0.0);
        assert!((d.omega_rad_s - 5f64.to_radians()).abs() < 1e-12);
        assert!(dwa.last_cycle().scores.is_none());
        assert_eq!(dwa.predicted_trajectory().len(), steps + 1);
        // Goal to the right: the other edge.
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(1.97, 0.5),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert!((d.omega_rad_s + 5f64.to_radians()).abs() < 1e-12);
        assert_ne!(d.outcome, LocalOutcome::Selected);
    }

    #[test]
    fn no_admissible_at_speed_brakes_along_the_current_arc() {
        // Overlapping the wall at 0.3 m/s, turning at 0.1 rad/s: the window cannot stop the
        // robot this period, so it keeps the curvature (0.1 / 0.3) at the slowest speed.
        let (g, c) = room(Some(10));
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let params = DwaParams::paper_simulation().with_profile(Profile::Paper);
        let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
        let s = RobotState::new(Pose2::new(1.97, 2.0, 0.0), 0.3, 0.1);
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(1.97, 3.5),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert_eq!(d.outcome, LocalOutcome::NoAdmissible);
        assert!((d.v_m_s - 0.28).abs() < 1e-12, "{}", d.v_m_s);
        assert!(
            (d.omega_rad_s - 0.1 * 0.28 / 0.3).abs() < 1e-12,
            "{}",
            d.omega_rad_s
        );
    }

    #[test]
    fn scores_are_normalised_across_the_admissible_set() {
        // Three samples (v = 0.48, 0.5, 0.52; ω = 0) in an empty room, with a global cost.
        let (g, c) = room(None);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let params = DwaParams {
            sampling: Sampling::Counts {
                v_samples: 3,
                omega_samples: 1,
            },
            ..DwaParams::paper_simulation()
        };
        let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
        let s = RobotState::new(Pose2::new(1.0, 1.5, 0.2), 0.5, 0.0);
        let goal = Point2::new(3.0, 3.0);
        let cost = |p: Point2| p.x;
        let w = Weights::paper();
        let d = ask(&mut dwa, &s, goal, &view, w, Some(&cost), None).unwrap();
        let (chosen_v, chosen_scores) = (d.v_m_s, dwa.last_cycle().scores);
        let xs = dwa.last_samples();
        assert_eq!(xs.len(), 3);
        assert!(xs.iter().all(|x| x.admissible));
        let sum = |f: fn(&ScoreTerms) -> f64| xs.iter().map(|x| f(&x.scores.raw)).sum::<f64>();
        let (sh, ss, sd, sg) = (
            sum(|t| t.heading),
            sum(|t| t.velocity),
            sum(|t| t.obstacle),
            sum(|t| t.global),
        );
        assert!((ss - 1.5).abs() < 1e-12);
        let mut best = 0;
        for (i, x) in xs.iter().enumerate() {
            let r = x.scores.raw;
            let n = x.scores.normalised;
            assert!((n.heading - r.heading / sh).abs() < 1e-12);
            assert!((n.velocity - r.velocity / 1.5).abs() < 1e-12);
            assert!((n.obstacle - r.obstacle / sd).abs() < 1e-12);
            assert!((n.global - (1.0 - r.global / sg)).abs() < 1e-12);
            let total = 0.3 * n.heading + 0.1 * n.velocity + 0.4 * n.obstacle + 0.2 * n.global;
            assert!((x.scores.total - total).abs() < 1e-12);
            if x.scores.total > xs[best].scores.total {
                best = i;
            }
        }
        assert_eq!(chosen_v, xs[best].v_m_s);
        assert_eq!(chosen_scores, Some(xs[best].scores));
        // The global cost of a sample is its end x: 1 + v · 3 · cos 0.2 (+ the turn, none).
        let end_x = 1.0 + 0.48 * 3.0 * 0.2f64.cos();
        assert!((xs[0].scores.raw.global - end_x).abs() < 1e-9);
    }

    #[test]
    fn all_zero_terms_contribute_nothing() {
        let (g, c) = room(None);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let mut dwa = Dwa::new(
            RobotLimits::paper_simulation(),
            DwaParams::paper_simulation(),
        )
        .unwrap();
        let s = RobotState::new(Pose2::new(2.0, 2.0, 0.0), 0.0, 0.0);
        let zero = |_: Point2| 0.0;
        // Goal at the robot: every heading is π; the global cost is 0 everywhere (Σ = 0).
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(2.0, 2.0),
            &view,
            Weights::paper(),
            Some(&zero),
            Some(0.0),
        )
        .unwrap();
        let (v, w) = (d.v_m_s, d.omega_rad_s);
        for x in dwa.last_samples() {
            assert_eq!(x.scores.normalised.global, 0.0);
            // Stop-at-goal caps v at 0: S = 0 for all, Σ = 0.
            assert_eq!(x.scores.normalised.velocity, 0.0);
            assert!(x.scores.total.is_finite());
        }
        assert_eq!(v, 0.0);
        assert!(w.is_finite());
    }

    #[test]
    fn rejects_bad_inputs_without_panicking() {
        let (g, c) = room(None);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let mut dwa = Dwa::new(
            RobotLimits::paper_simulation(),
            DwaParams::paper_simulation(),
        )
        .unwrap();
        let s = RobotState::new(Pose2::new(f64::NAN, 2.0, 0.0), 0.0, 0.0);
        assert!(matches!(
            ask(
                &mut dwa,
                &s,
                Point2::new(1.0, 1.0),
                &view,
                Weights::paper(),
                None,
                None
            ),
            Err(LocalError::InvalidInput {
                name: "state.pose.x",
                ..
            })
        ));
        let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.0, 0.0);
        let nan = |_: Point2| f64::NAN;
        assert!(matches!(
            ask(
                &mut dwa,
                &s,
                Point2::new(3.0, 2.0),
                &view,
                Weights::paper(),
                Some(&nan),
                None
            ),
            Err(LocalError::InvalidGlobalCost { .. })
        ));
        assert!(
            ask(
                &mut dwa,
                &s,
                Point2::new(3.0, 2.0),
                &view,
                Weights::paper(),
                None,
                Some(-1.0)
            )
            .is_err()
        );
        let bad = Weights {
            heading: -1.0,
            ..Weights::paper()
        };
        assert!(ask(&mut dwa, &s, Point2::new(3.0, 2.0), &view, bad, None, None).is_err());
        let params = DwaParams {
            dt_s: 0.0,
            ..DwaParams::paper_simulation()
        };
        assert!(matches!(
            Dwa::new(RobotLimits::paper_simulation(), params),
            Err(LocalError::InvalidParameter { name: "dt_s", .. })
        ));
        let params = DwaParams {
            sampling: Sampling::Resolution {
                v_res_m_s: 1e-9,
                omega_res_rad_s: 1e-9,
            },
            ..DwaParams::paper_simulation()
        };
        assert!(matches!(
            Dwa::new(RobotLimits::paper_simulation(), params),
            Err(LocalError::TooManySamples { .. })
        ));
        // Each alone in range, together far beyond a control period (regression: 1e-5 m/s
        // samples over a 999 s horizon took 140-310 ms per cycle).
        let params = DwaParams {
            sampling: Sampling::Resolution {
                v_res_m_s: 1e-5,
                omega_res_rad_s: 1f64.to_radians(),
            },
            horizon_s: 999.0,
            ..DwaParams::paper_simulation()
        };
        assert!(matches!(
            Dwa::new(RobotLimits::paper_simulation(), params),
            Err(LocalError::TooMuchWork { .. })
        ));
        // Outside the map: everything touches at once, still a finite answer.
        let s = RobotState::new(Pose2::new(-3.0, 2.0, 0.0), 0.0, 0.0);
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(3.0, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert!(d.v_m_s.is_finite() && d.omega_rad_s.is_finite());
    }

    #[test]
    fn the_window_follows_the_callers_period_within_the_sized_bound() {
        let (g, c) = room(None);
        let view = ObstacleView::new(&g, &c, &[]).unwrap();
        let limits = RobotLimits::paper_simulation();
        let mut dwa = Dwa::new(limits, DwaParams::paper_simulation()).unwrap();
        // Sized for 0.1 s: 7 v samples (0.04 m/s wide at 0.01) x 13 ω samples (10° at 1°).
        let bound = dwa.max_axis.0 * dwa.max_axis.1;
        assert_eq!(bound, 7 * 13);
        let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.3, 0.0);
        for dt_s in [0.02, 0.05, 0.1, 0.2, 0.5, 3.0] {
            let request = LocalRequest {
                state: s,
                local_goal: Point2::new(3.5, 2.5),
                view,
                weights: None,
                global_cost: None,
                braking_room_m: None,
                dt_s,
            };
            let cmd = dwa.command(&request).unwrap();
            let window = limits.reachable_window(&s, dt_s);
            assert_eq!(dwa.last_cycle().window, window);
            assert!(
                window.contains(cmd.v_m_s, cmd.omega_rad_s, 1e-12),
                "{dt_s}: {cmd:?}"
            );
            // The accelerations stay within the limits for the caller's period.
            assert!((cmd.v_m_s - s.v_m_s).abs() <= limits.linear_accel_m_s2 * dt_s + 1e-12);
            assert!(cmd.omega_rad_s.abs() <= limits.angular_accel_rad_s2 * dt_s + 1e-12);
            let n = dwa.last_samples().len();
            assert!(n <= bound, "{dt_s}: {n} samples");
            // A longer period coarsens the lattice but keeps the window's corners.
            for (v, w) in [
                (window.v_min_m_s, window.omega_min_rad_s),
                (window.v_max_m_s, window.omega_max_rad_s),
            ] {
                assert!(
                    dwa.last_samples()
                        .iter()
                        .any(|x| x.v_m_s == v && x.omega_rad_s == w)
                );
            }
        }
        for dt_s in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            let request = LocalRequest {
                state: s,
                local_goal: Point2::new(3.5, 2.5),
                view,
                weights: None,
                global_cost: None,
                braking_room_m: None,
                dt_s,
            };
            assert!(matches!(
                dwa.command(&request),
                Err(LocalError::InvalidInput { name: "dt_s", .. })
            ));
        }
    }

    #[test]
    fn paper_cycle_has_55_samples() {
        let g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
        let cl = ClearanceMap::new(&g);
        let view = ObstacleView::new(&g, &cl, &[]).unwrap();
        let mut dwa = Dwa::new(
            RobotLimits::paper_simulation(),
            DwaParams::paper_simulation(),
        )
        .unwrap();
        let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.5, 0.0);
        let d = ask(
            &mut dwa,
            &s,
            Point2::new(3.0, 2.0),
            &view,
            Weights::paper(),
            None,
            None,
        )
        .unwrap();
        assert_eq!(dwa.last_samples().len(), 55);
        assert_eq!(dwa.predicted_trajectory().len(), 31);
        assert_eq!(d.outcome, LocalOutcome::Selected);
    }
}
