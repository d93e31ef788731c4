//! The algorithms the benchmarks compare, one row each: how to name it, whether it is a global
//! planner (a planned path) or a navigator (a simulated run), and how to build it in a profile.

use anyhow::Result;
use safenav::{
    AntColony, AntColonyParams, ClearanceMap, GlobalPlanner, GridPlanner, GridPlannerParams,
    NavAlgorithm, OccupancyGrid, Profile, Rrt, RrtParams,
};

/// One algorithm of a comparison table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Algorithm {
    /// Traditional A*: the kernel alone (Fig. 5a).
    TraditionalAstar,
    /// Traditional A* + key turning node extraction, no safety matrix (Fig. 5b).
    AstarKeyNodes,
    /// Improved A* without key turning node extraction: the safety matrix alone (Fig. 5c).
    AstarSafetyMatrix,
    /// Improved A*: safety matrix + key turning nodes (Fig. 5d).
    ImprovedAstar,
    /// RRT (ref [8], Table 2), default parameters, seeded per run.
    Rrt,
    /// Ant colony (Table 2), default parameters, seeded per run.
    AntColony,
    /// Traditional DWA straight at the goal (Fig. 8a).
    Dwa,
    /// Adaptive-weight DWA straight at the goal (Fig. 8b).
    ImprovedDwa,
    /// Traditional A* + traditional DWA (ref [15]).
    AstarDwa,
    /// Ant colony global path + artificial potential field local planner (the paper's AC-APF
    /// baseline), its colony seeded per run.
    AcApf,
    /// The paper's fusion: improved A* + improved DWA with the global path term.
    Fusion,
}

/// What running an algorithm produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A global planner: one planned path, no simulation.
    Global,
    /// A navigator simulated through `run_scenario`.
    Navigator(NavAlgorithm),
}

impl Algorithm {
    /// The identifier used in CSV files.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::TraditionalAstar => "traditional-astar",
            Algorithm::AstarKeyNodes => "astar-key-nodes",
            Algorithm::AstarSafetyMatrix => "astar-safety-matrix",
            Algorithm::ImprovedAstar => "improved-astar",
            Algorithm::Rrt => "rrt",
            Algorithm::AntColony => "ant-colony",
            Algorithm::Dwa => "dwa",
            Algorithm::ImprovedDwa => "improved-dwa",
            Algorithm::AstarDwa => "astar-dwa",
            Algorithm::AcApf => "ac-apf",
            Algorithm::Fusion => "fusion",
        }
    }

    /// The name used in tables, figures and claims.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::TraditionalAstar => "traditional A*",
            Algorithm::AstarKeyNodes => "A* + key nodes only",
            Algorithm::AstarSafetyMatrix => "A* + safety matrix only",
            Algorithm::ImprovedAstar => "improved A*",
            Algorithm::Rrt => "RRT",
            Algorithm::AntColony => "ant colony",
            Algorithm::Dwa => "DWA",
            Algorithm::ImprovedDwa => "improved DWA",
            Algorithm::AstarDwa => "A*-DWA",
            Algorithm::AcApf => "AC-APF",
            Algorithm::Fusion => "fusion (this paper)",
        }
    }

    pub fn kind(self) -> Kind {
        match self {
            Algorithm::TraditionalAstar
            | Algorithm::AstarKeyNodes
            | Algorithm::AstarSafetyMatrix
            | Algorithm::ImprovedAstar
            | Algorithm::Rrt
            | Algorithm::AntColony => Kind::Global,
            Algorithm::Dwa => Kind::Navigator(NavAlgorithm::Dwa),
            Algorithm::ImprovedDwa => Kind::Navigator(NavAlgorithm::ImprovedDwa),
            Algorithm::AstarDwa => Kind::Navigator(NavAlgorithm::AstarDwa),
            Algorithm::AcApf => Kind::Navigator(NavAlgorithm::AcApf),
            Algorithm::Fusion => Kind::Navigator(NavAlgorithm::Fusion),
        }
    }

    /// Whether the algorithm itself draws random numbers (so it is run `--runs` times even on a
    /// world without random obstacles).
    pub fn is_stochastic(self) -> bool {
        matches!(
            self,
            Algorithm::Rrt | Algorithm::AntColony | Algorithm::AcApf
        )
    }

    /// Whether its path is reduced to key turning nodes (so the figure marks them).
    pub fn has_key_nodes(self) -> bool {
        matches!(
            self,
            Algorithm::AstarKeyNodes | Algorithm::ImprovedAstar | Algorithm::AntColony
        )
    }

    /// The grid planner parameters of an A* variant in `profile`; `None` for other algorithms.
    /// The ablations switch one part of improved A* at a time: key nodes only = traditional A*
    /// with improved A*'s key node rule; safety matrix only = improved A* (with its radius limit
    /// in the safenav profile) returning every grid cell.
    fn grid_params(self, profile: Profile) -> Option<GridPlannerParams> {
        let improved = GridPlannerParams::improved(profile);
        match self {
            Algorithm::TraditionalAstar => Some(GridPlannerParams::traditional(profile)),
            Algorithm::AstarKeyNodes => Some(GridPlannerParams {
                key_nodes: improved.key_nodes,
                ..GridPlannerParams::traditional(profile)
            }),
            Algorithm::AstarSafetyMatrix => Some(GridPlannerParams {
                key_nodes: None,
                ..improved
            }),
            Algorithm::ImprovedAstar => Some(improved),
            _ => None,
        }
    }

    /// Builds the global planner of this algorithm for `grid` (whose clearance is `clearance`).
    /// `seed` drives the stochastic planners. RRT and ant colony have no profile-specific
    /// options: both profiles run the same planner with the same seeds, so their rows are equal
    /// (kept in both so that each profile's table is complete).
    pub fn global_planner(
        self,
        grid: &OccupancyGrid,
        clearance: &ClearanceMap,
        profile: Profile,
        safety_distance_m: f64,
        robot_radius_m: f64,
        seed: u64,
    ) -> Result<Box<dyn GlobalPlanner>> {
        match self {
            Algorithm::Rrt => {
                let params = RrtParams {
                    seed,
                    ..RrtParams::default()
                };
                let rrt = Rrt::with_clearance(grid, clearance.clone(), params, robot_radius_m)?;
                return Ok(Box::new(rrt));
            }
            Algorithm::AntColony => {
                let params = AntColonyParams {
                    seed,
                    ..AntColonyParams::default()
                };
                let aco =
                    AntColony::with_clearance(grid, clearance.clone(), params, robot_radius_m)?;
                return Ok(Box::new(aco));
            }
            _ => {}
        }
        let Some(mut params) = self.grid_params(profile) else {
            anyhow::bail!("{} is not a global planner", self.label());
        };
        params.safety_distance_m = safety_distance_m;
        params.robot_radius_m = robot_radius_m;
        let planner = GridPlanner::with_clearance(self.label(), grid, clearance.clone(), params)?;
        Ok(Box::new(planner))
    }
}
