//! The paper's algorithms as navigator presets: each is a (global planner, local planner,
//! switches) triple of [`NavigatorParams`], with the profile expanded here, once.

use serde::{Deserialize, Serialize};

use crate::global::aco::AntColonyParams;
use crate::global::grid_planner::GridPlannerParams;
use crate::global::turning::KeyNodeRule;
use crate::local::apf::ApfParams;
use crate::local::dwa::DwaParams;
use crate::local::robot::RobotLimits;
use crate::nav::occupancy::UnknownSpace;
use crate::nav::params::{GlobalChoice, LocalChoice, NavigatorParams};
use crate::nav::recovery::RecoveryParams;
use crate::profile::Profile;

/// The navigation algorithms of the paper, as presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NavAlgorithm {
    /// Improved A* + improved DWA with the global path term (the paper's method).
    Fusion,
    /// Traditional A* + traditional DWA with the global term (ref \[15\]).
    AstarDwa,
    /// Traditional DWA straight at the goal.
    Dwa,
    /// Improved (adaptive-weight) DWA straight at the goal.
    ImprovedDwa,
    /// Ant colony global path + artificial potential field (ref \[20\]).
    AcApf,
}

impl NavAlgorithm {
    /// Every algorithm, in report order.
    pub const ALL: [NavAlgorithm; 5] = [
        NavAlgorithm::Fusion,
        NavAlgorithm::AstarDwa,
        NavAlgorithm::Dwa,
        NavAlgorithm::ImprovedDwa,
        NavAlgorithm::AcApf,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            NavAlgorithm::Fusion => "fusion",
            NavAlgorithm::AstarDwa => "astar-dwa",
            NavAlgorithm::Dwa => "dwa",
            NavAlgorithm::ImprovedDwa => "improved-dwa",
            NavAlgorithm::AcApf => "ac-apf",
        }
    }
}

impl NavigatorParams {
    /// `algorithm` in `profile` with the paper's simulated robot (section 5.1):
    ///
    /// | preset | global | local | adaptive | safenav switches |
    /// |---|---|---|---|---|
    /// | fusion | improved A* | DWA + η G' | yes | all |
    /// | astar-dwa | traditional A*, plain key nodes | DWA + η G' | no | all |
    /// | dwa | none | DWA | no | all but replanning |
    /// | improved-dwa | none | DWA | yes | all but replanning |
    /// | ac-apf | ant colony | APF | no | stop at goal only |
    ///
    /// The safenav switches: replanning after 2 s without progress, corner speeds, accepted
    /// risk not charged again, patrol turns predicted, stopping at the goal, detours around
    /// patrols, replanning as soon as a learned obstacle blocks the route (between cycles), a
    /// look-ahead point on the leg and recovery behaviours (not for ac-apf, the paper's plan-once baseline); for the
    /// grid planners also unknown space planned through as free but costed.
    pub fn preset(algorithm: NavAlgorithm, profile: Profile) -> Self {
        let safenav = profile == Profile::Safenav;
        let global = match algorithm {
            NavAlgorithm::Fusion => GlobalChoice::Grid(GridPlannerParams::improved(profile)),
            NavAlgorithm::AstarDwa => {
                let mut p = GridPlannerParams::traditional(profile);
                p.key_nodes = Some(KeyNodeRule::Plain);
                GlobalChoice::Grid(p)
            }
            NavAlgorithm::Dwa | NavAlgorithm::ImprovedDwa => GlobalChoice::None,
            NavAlgorithm::AcApf => GlobalChoice::AntColony(AntColonyParams::default()),
        };
        let ac_apf = algorithm == NavAlgorithm::AcApf;
        let apf = ApfParams {
            stop_at_goal: safenav,
            ..ApfParams::default()
        };
        Self {
            global,
            local: if ac_apf {
                LocalChoice::Apf
            } else {
                LocalChoice::Dwa
            },
            adaptive_weights: matches!(algorithm, NavAlgorithm::Fusion | NavAlgorithm::ImprovedDwa),
            limits: RobotLimits::paper_simulation().with_profile(profile),
            dwa: DwaParams::paper_simulation().with_profile(profile),
            apf,
            safety_distance_m: 0.2,
            waypoint_radius_m: 0.2,
            goal_tolerance_m: 0.1,
            // AC-APF does not replan (the paper's baseline plans once).
            replan_after_s: (safenav && !ac_apf).then_some(2.0),
            corner_speed_cap: safenav && !ac_apf,
            charge_accepted_risk: !safenav,
            predict_turns: safenav && !ac_apf,
            detour_patrols_after_s: (safenav && !ac_apf).then_some(4.0),
            cross_patrols: safenav && !ac_apf,
            replan_when_blocked: safenav && !ac_apf,
            replan_between_cycles: safenav && !ac_apf,
            lookahead_turn_radii: (safenav && !ac_apf).then_some(2.0),
            recovery: (safenav && !ac_apf).then(RecoveryParams::default),
            unknown_space: (safenav && matches!(global, GlobalChoice::Grid(_)))
                .then(UnknownSpace::default),
        }
    }
}
