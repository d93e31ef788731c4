//! What configures a navigator: which global and local planner, the robot, and the named
//! switches that the profiles expand into (see [`crate::NavAlgorithm`] for the presets).

use serde::{Deserialize, Serialize};

use crate::global::aco::AntColonyParams;
use crate::global::grid_planner::GridPlannerParams;
use crate::local::apf::ApfParams;
use crate::local::dwa::DwaParams;
use crate::local::robot::RobotLimits;
use crate::nav::error::NavError;
use crate::nav::occupancy::UnknownSpace;
use crate::nav::presets::NavAlgorithm;
use crate::nav::recovery::RecoveryParams;
use crate::profile::Profile;

/// The global planner of a navigator. Its key turning nodes (or every cell centre) after the
/// start are the local planner's successive local goals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GlobalChoice {
    /// No global planner: the local planner heads straight for the goal (the paper's Fig. 8).
    None,
    /// Traditional or improved A* ([`crate::GridPlanner`]); its `safety_distance_m` and
    /// `robot_radius_m` are taken from [`NavigatorParams`] (one source of truth).
    Grid(GridPlannerParams),
    /// The ant colony ([`crate::AntColony`]); its `seed` seeds every plan.
    AntColony(AntColonyParams),
}

/// The local planner of a navigator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LocalChoice {
    /// The Dynamic Window Approach ([`crate::Dwa`], with [`NavigatorParams::dwa`]).
    Dwa,
    /// The artificial potential field ([`crate::Apf`], with [`NavigatorParams::apf`]).
    Apf,
}

/// Everything that configures a navigator. Build it from a preset
/// ([`NavigatorParams::preset`], or [`Default`]: the fusion in the safenav profile) and change
/// what you need; every difference between the paper and safenav is one of the switches below.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NavigatorParams {
    /// The global planner.
    pub global: GlobalChoice,
    /// The local planner.
    pub local: LocalChoice,
    /// The adaptive weight strategy (section 3.2) sets the DWA's weights each cycle; otherwise
    /// they are fixed.
    pub adaptive_weights: bool,
    /// Robot limits. Its `radius_m` is the footprint: the disc that must never touch an obstacle.
    pub limits: RobotLimits,
    /// DWA parameters (weights α β γ η among them), used when `local` is [`LocalChoice::Dwa`].
    pub dwa: DwaParams,
    /// APF parameters, used when `local` is [`LocalChoice::Apf`].
    pub apf: ApfParams,
    /// Safety distance `L` (m): how far the global plan keeps from obstacles where it can (eqs
    /// 4-7) and the scale of the adaptive conditions (eqs 17-20). Not the footprint: that is
    /// `limits.radius_m`.
    pub safety_distance_m: f64,
    /// A local goal counts as passed within this distance (m). Default 0.2.
    pub waypoint_radius_m: f64,
    /// The goal is reached within this distance of the robot's centre (m): the navigator then
    /// commands a stop and reports [`crate::NavStatus::Arrived`]. Default 0.1.
    pub goal_tolerance_m: f64,
    /// Replan when the path is blocked and no progress was made for this long (s); `None`
    /// never replans (the paper). Default: 2 s in the safenav profile.
    pub replan_after_s: Option<f64>,
    /// Slow down before each turn of the global path to the speed at which the robot can make
    /// it (safenav). The paper's robot turns at most 20°/s, a 0.86 m radius at 0.3 m/s, too wide
    /// for the 0.6-0.8 m openings of its own maps.
    pub corner_speed_cap: bool,
    /// Charge `a S(p)` of eq 21 also on the cells the global path passes through (the paper,
    /// literally). safenav charges it only off the path: the planner accepted that risk.
    pub charge_accepted_risk: bool,
    /// Predict that moving obstacles turn back at walls and where they were seen turning
    /// ([`crate::PatrolTracker`]; safenav): the DWA then also avoids their mirror images.
    pub predict_turns: bool,
    /// When the robot has made no progress for this long (s) and a moving obstacle patrols
    /// across its route (both ends of its sweep seen), plan around the sweep: the same global
    /// planner on the known map with the sweep marked occupied. Taken when such a path exists;
    /// where every way crosses a sweep, the plan that charges each sweep cell as 5 cells of
    /// path is taken when it spends at least a cell's length less inside the sweeps than the
    /// current route (it crosses a patrol's line instead of running along it); otherwise the
    /// robot keeps waiting for the way to clear (a patrol across the only door).
    /// `None` never detours (the paper). safenav: 4 s.
    #[serde(default)]
    pub detour_patrols_after_s: Option<f64>,
    /// Cross a patrol's line as one planned manoeuvre when the robot waits beside its sweep on
    /// the route (both ends seen): straight along the heading at the acceleration limit, then
    /// braking to rest beyond the sweep, taken and kept only while all of it, a rest of
    /// [`DwaParams::rest_horizon_s`](crate::DwaParams::rest_horizon_s) included, keeps the
    /// margin from the walls and from every predicted obstacle (safenav). The DWA's rollouts hold
    /// one velocity within a cycle's reach of the current one, so from rest it sees only creeping
    /// into the sweep, which the patrol meets.
    #[serde(default)]
    pub cross_patrols: bool,
    /// Replan as soon as obstacles learned since the last plan block the remaining route, not
    /// only after [`NavigatorParams::replan_after_s`] without progress (safenav): a robot without
    /// a prior map learns its obstacles as it drives, and driving on toward a leg it knows to be
    /// blocked only brings it to a stop against it. Needs `replan_after_s`.
    #[serde(default)]
    pub replan_when_blocked: bool,
    /// Run those replans between cycles (safenav): the cycle that finds the route blocked asks
    /// for a replan and drives on the current route (its local planner already avoids what was
    /// sensed), the replan runs after the command was sent ([`crate::Navigator::between_cycles`],
    /// [`crate::Controller::between_cycles`]) and the next cycle drives on the new route. A
    /// replan costs as much as a heavy cycle again; run inside the cycle, it doubles that
    /// cycle's latency. false: replan inside the cycle. The recovery behaviours' replan runs in
    /// the cycle either way (the robot is at rest).
    #[serde(default)]
    pub replan_between_cycles: bool,
    /// Head for a point on the current leg this many full-speed turning radii (`v_max / ω_max`)
    /// ahead of the robot's projection onto the leg (the leg's end when that is nearer), instead
    /// of for the leg's end (safenav: 2; `None`: the leg's end, the paper). A robot that drifted
    /// off its leg (after a wide corner, around an obstacle) then steers back onto the leg, which
    /// the global plan keeps clear, instead of cutting toward the next key node past whatever lies
    /// between: in cluttered fields with narrow gaps this is what brings it into a gap aligned.
    /// A slow-turning robot (the paper's 20°/s at 0.5 m/s: 2.9 m) is barely affected.
    #[serde(default)]
    pub lookahead_turn_radii: Option<f64>,
    /// Recovery behaviours when no progress is made (rotate, back up, replan, then
    /// [`crate::NavStatus::Stuck`]; see [`RecoveryParams`]). `None`: none, the robot keeps
    /// trying (the paper). safenav: [`RecoveryParams::default`].
    #[serde(default)]
    pub recovery: Option<RecoveryParams>,
    /// Track what the sensor has seen (unknown, free, occupied) and plan through unknown cells
    /// as free but costed ([`UnknownSpace`]; safenav, with a grid planner). `None`: the map's
    /// unknown cells are obstacles and its free cells are taken as seen (the paper).
    #[serde(default)]
    pub unknown_space: Option<UnknownSpace>,
}

impl Default for NavigatorParams {
    /// The fusion in the safenav profile with the paper's simulated robot.
    fn default() -> Self {
        Self::preset(NavAlgorithm::Fusion, Profile::Safenav)
    }
}

impl NavigatorParams {
    /// The paper's simulation parameters (section 5.1) for `algorithm` in `profile`; the same
    /// as [`NavigatorParams::preset`].
    pub fn paper_simulation(algorithm: NavAlgorithm, profile: Profile) -> Self {
        Self::preset(algorithm, profile)
    }

    /// Checks every parameter the navigator itself reads (the planners check theirs).
    pub(crate) fn validate(&self) -> Result<(), NavError> {
        let bad = |name, value: f64| {
            Err(NavError::InvalidParameter {
                name,
                reason: format!("must be a finite number > 0, got {value}"),
            })
        };
        for (name, value) in [
            ("safety_distance_m", self.safety_distance_m),
            ("waypoint_radius_m", self.waypoint_radius_m),
            ("goal_tolerance_m", self.goal_tolerance_m),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, value);
            }
        }
        if let Some(r) = self.replan_after_s
            && !(r.is_finite() && r > 0.0)
        {
            return bad("replan_after_s", r);
        }
        if let Some(r) = self.detour_patrols_after_s
            && !(r.is_finite() && r > 0.0)
        {
            return bad("detour_patrols_after_s", r);
        }
        if let Some(k) = self.lookahead_turn_radii
            && !(k.is_finite() && k > 0.0)
        {
            return bad("lookahead_turn_radii", k);
        }
        if let Some(r) = &self.recovery {
            r.validate()?;
        }
        if let Some(u) = &self.unknown_space {
            u.validate()?;
        }
        Ok(())
    }

    /// The grid planner's parameters with the navigator's safety distance and footprint.
    pub(crate) fn grid_params(&self, base: GridPlannerParams) -> GridPlannerParams {
        let mut p = base;
        p.safety_distance_m = self.safety_distance_m;
        p.robot_radius_m = self.limits.radius_m;
        p
    }
}
