//! The DWA's parameters: velocity sampling, eq 11's reading, what `D` measures, the weights of
//! eq 13/21, and the bounds on one cycle's work.

use serde::{Deserialize, Serialize};

use crate::local::LocalError;
use crate::local::robot::{non_negative, positive};
use crate::profile::Profile;

/// The most velocity samples one cycle may evaluate.
pub const MAX_SAMPLES: usize = 100_000;
/// The most prediction steps a horizon may need.
pub const MAX_STEPS: usize = 10_000;
/// The most trajectory steps (samples x prediction steps) one cycle may trace: about 10-20 ms
/// at the measured 5-10 ns per step, already beyond a 0.1 s control period's comfort; the paper's
/// parameters trace 1 650, a 20 x 20 grid over 3 s 12 000.
pub const MAX_TRAJECTORY_STEPS: usize = 2_000_000;

/// The safenav profile's [`DwaParams::rest_horizon_s`] (s): long enough for the paper's robot
/// (0.2 m/s²) to get clear of a lane once an obstacle coming down it is predicted to arrive,
/// and for a short patrol to come back: with 4 s the robot came to rest between two patrols, or
/// beside one whose return was 5-6 s away, and was met there (`bench soak` seeds 1-6, with the
/// blind-bet ranking: collisions 62 -> 49, reached 5902 -> 5902 of 6000).
pub const SAFENAV_REST_HORIZON_S: f64 = 8.0;

/// The longest [`DwaParams::rest_horizon_s`] (s): an hour.
pub const MAX_REST_HORIZON_S: f64 = 3600.0;

/// How the velocity window is sampled (see [`Dwa`](crate::Dwa), step 2, for the exact lattice).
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

/// How eq 11's braking constraint is read (`docs/paper-notes.md`, "Local planning").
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
    /// The paper's eq 16 read literally: the smallest clearance from the robot's surface over the predicted
    /// positions (0 once it touches), capped at `D_max`.
    Clearance,
    /// Fox, Burgard & Thrun 1997's `dist`: the arc length the robot can drive along the
    /// trajectory before its first contact, `D_max` when it never touches. A trajectory that
    /// merely passes near an obstacle is not penalised for it, so the robot no longer slows down
    /// whenever a wall enters its horizon.
    ArcToContact,
}

/// Where along a predicted trajectory the heading term `H` (eq 14) is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeadingPoint {
    /// Paper: at the end of the horizon (eq 14's `θ_end`).
    #[default]
    HorizonEnd,
    /// safenav: at the first pose at or after the braking time `T + v_max / v̇_b` (the control
    /// period, then the longest braking from any speed), the same time for every sample. The
    /// next cycles can still change everything after that time, so the direction the robot
    /// faces there is what a command commits it to (Fox, Burgard & Thrun 1997 judge the heading
    /// after the next interval and braking). Judged at the horizon's end, every trajectory that
    /// would pass a look-ahead point within the horizon ends past it and scores as facing away:
    /// the robot crept at `look-ahead / horizon` (0.18 m/s of its 0.5 in the clutter fields) and
    /// ran out of time. Where braking from the top speed takes longer than the horizon (the
    /// paper's robot: 1 m/s at 0.2 m/s², 5 s), the braking time of the cycle's fastest sample
    /// instead, but at least that of stopping a full-rate turn: the paper's robot otherwise
    /// crept at 0.02-0.2 m/s between the close key nodes of paper-30b.
    BrakingTime,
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
    /// ([`LocalOutcome::Evading`](crate::LocalOutcome::Evading)).
    pub dynamic_contact_inadmissible: bool,
    /// Cap `|v| <= sqrt(2 v̇_b g)` when the caller passes the final goal distance `g`, so the robot
    /// can stop on the goal (safenav); ignored otherwise (paper).
    pub stop_at_goal: bool,
    /// With [`Admissibility::BrakingArc`]: keep the robot's clearance margin
    /// ([`RobotLimits::clearance_margin_m`](crate::RobotLimits::clearance_margin_m), or the
    /// request's): samples that can stop before their footprint comes within the margin of a
    /// static obstacle, and never come within it of a moving one over the horizon, are chosen
    /// before any that cannot (the margin is given up only when no sample keeps it), and `D`
    /// measures the arc before the margin is entered (safenav).
    #[serde(default)]
    pub keep_margin: bool,
    /// With [`Admissibility::BrakingArc`]: prefer samples from which the robot can still brake
    /// to rest and stay there [`DwaParams::rest_horizon_s`] without a moving obstacle reaching
    /// it (passive safety, Fraichard & Asama 2004), so it never drives into a moving obstacle
    /// and never stops where one will run into it (safenav).
    #[serde(default)]
    pub passive_safety: bool,
    /// How long a braked robot must stay untouched at rest for [`DwaParams::passive_safety`]
    /// (s, finite, >= 0). safenav: 4.
    #[serde(default)]
    pub rest_horizon_s: f64,
    /// Reverse (`v < 0`) only when no forward sample is admissible: backing up is a way out,
    /// not a way to drive (safenav; a robot whose `min_speed_m_s` is 0 never reverses anyway).
    /// A reversing robot eases its reverse as soon as that is as safe as holding it.
    #[serde(default)]
    pub reverse_only_to_escape: bool,
    /// With [`DwaParams::passive_safety`]: where only bets on driving on are admissible (samples
    /// the robot could not brake safely from), take the best one with an exit, and where none
    /// of the best eight has one, brake safely if the robot can, even where braking is met if
    /// held. A bet without an exit (a blind bet) is one whose braking would meet a moving
    /// obstacle before the robot is at rest, and from which no later braking (after holding it
    /// 2, 4, 8, ... periods, within the horizon) is safe either (safenav).
    #[serde(default)]
    pub brake_before_blind_bets: bool,
    /// Where the heading term is measured. Paper: [`HeadingPoint::HorizonEnd`]; safenav:
    /// [`HeadingPoint::BrakingTime`].
    #[serde(default)]
    pub heading_point: HeadingPoint,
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
            keep_margin: true,
            passive_safety: true,
            rest_horizon_s: SAFENAV_REST_HORIZON_S,
            reverse_only_to_escape: true,
            brake_before_blind_bets: true,
            heading_point: HeadingPoint::BrakingTime,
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
        self.keep_margin = safenav;
        self.passive_safety = safenav;
        self.rest_horizon_s = if safenav { SAFENAV_REST_HORIZON_S } else { 0.0 };
        self.reverse_only_to_escape = safenav;
        self.brake_before_blind_bets = safenav;
        self.heading_point = if safenav {
            HeadingPoint::BrakingTime
        } else {
            HeadingPoint::HorizonEnd
        };
        self
    }

    /// The prediction step (`1..=steps`) at whose pose the heading term is measured
    /// ([`DwaParams::heading_point`]) for a robot of top speed `max_speed_m_s` (m/s, the larger
    /// of the two directions) braking at `decel_m_s2`, in a cycle whose fastest sample has
    /// speed `top_speed_m_s` (absolute); the robot turns at most `max_omega_rad_s` and stops a
    /// turn at `angular_decel_rad_s2`.
    pub fn heading_step(
        &self,
        max_speed_m_s: f64,
        top_speed_m_s: f64,
        decel_m_s2: f64,
        max_omega_rad_s: f64,
        angular_decel_rad_s2: f64,
    ) -> usize {
        let steps = self.steps();
        let step_at = |braking_s: f64| {
            let k = ((self.control_period_s + braking_s) / self.dt_s * (1.0 - 1e-9)).ceil();
            if k.is_nan() || k >= steps as f64 {
                steps
            } else if k >= 1.0 {
                k as usize
            } else {
                1
            }
        };
        match self.heading_point {
            HeadingPoint::HorizonEnd => steps,
            HeadingPoint::BrakingTime => {
                let from_top = step_at(max_speed_m_s / decel_m_s2);
                if from_top < steps {
                    from_top
                } else {
                    step_at(
                        (top_speed_m_s / decel_m_s2).max(max_omega_rad_s / angular_decel_rad_s2),
                    )
                }
            }
        }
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
        non_negative("rest_horizon_s", self.rest_horizon_s)?;
        if self.rest_horizon_s > MAX_REST_HORIZON_S {
            return Err(LocalError::InvalidParameter {
                name: "rest_horizon_s",
                value: self.rest_horizon_s,
                reason: "must be at most 3600 s",
            });
        }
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
