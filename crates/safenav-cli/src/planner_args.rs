//! Command-line options of the grid planners, mapped onto `GridPlannerParams`.

use std::time::Duration;

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use safenav::{
    AntColonyParams, GridPlannerParams, Heuristic, KeyNodeRule, Profile, RrtParams, SafetyCheck,
    SafetyCost,
};

/// Which global planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlannerKind {
    /// Traditional A* (eqs 1-2).
    Astar,
    /// Improved A*: safety distance matrix + key turning nodes (section 2).
    ImprovedAstar,
    /// RRT in continuous space (ref [8], Table 2 baseline); seeded by --seed.
    Rrt,
    /// Ant colony on the grid (ref [7], Table 2 baseline); seeded by --seed; waypoints are its
    /// key turning nodes.
    AntColony,
}

impl PlannerKind {
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Astar => "astar",
            PlannerKind::ImprovedAstar => "improved-astar",
            PlannerKind::Rrt => "rrt",
            PlannerKind::AntColony => "ant-colony",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProfileArg {
    /// The paper as literally as it can be read.
    Paper,
    /// safenav's improved reading (default).
    Safenav,
}

impl From<ProfileArg> for Profile {
    fn from(p: ProfileArg) -> Self {
        match p {
            ProfileArg::Paper => Profile::Paper,
            ProfileArg::Safenav => Profile::Safenav,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HeuristicArg {
    Euclidean,
    Octile,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SafetyCostArg {
    /// Eq 5: a·S changes the expansion order only.
    Priority,
    /// a·S is a cost of entering a risky node, carried in G.
    Accumulated,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SafetyCheckArg {
    /// The four corners of the d x d window (paper).
    Corners,
    /// Exact clearance below L (safenav).
    Clearance,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum KeyNodesArg {
    /// Keep every cell of the grid path.
    None,
    /// Shortcut when the segment crosses no obstacle (paper).
    Plain,
    /// Shortcut only if it keeps min(L, replaced clearance) (safenav).
    ClearancePreserving,
}

/// Planner selection and algorithm options shared by the commands that plan.
#[derive(Debug, Clone, Args)]
pub struct PlannerArgs {
    /// The global planner [default: improved-astar for `plan`, astar for `movingai`].
    #[arg(long, value_enum)]
    pub planner: Option<PlannerKind>,
    /// Which reading of the paper: its defaults for every option below.
    #[arg(long, value_enum, default_value = "safenav")]
    pub profile: ProfileArg,
    /// H(n) [default: euclidean (paper), octile (safenav)].
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicArg>,
    /// Allow diagonal moves past a blocked orthogonal neighbour.
    #[arg(long)]
    pub corner_cutting: bool,
    /// Safety distance L in metres [default: the scenario's, else 0.2].
    #[arg(long, value_name = "M")]
    pub safety_distance: Option<f64>,
    /// Robot disc radius in metres [default: the scenario's, else 0.05].
    #[arg(long, value_name = "M")]
    pub robot_radius: Option<f64>,
    /// Weight a of the safety term, in cells [default: eq 6].
    #[arg(long, value_name = "CELLS")]
    pub weight_a: Option<f64>,
    /// Window size d of the safety matrix, odd >= 3 [default: eq 7].
    #[arg(long, value_name = "CELLS")]
    pub window_d: Option<usize>,
    /// How a·S enters the search [default: priority (paper), accumulated (safenav)].
    #[arg(long, value_enum)]
    pub safety_cost: Option<SafetyCostArg>,
    /// Which nodes are risky [default: corners (paper), clearance (safenav)].
    #[arg(long, value_enum)]
    pub safety_check: Option<SafetyCheckArg>,
    /// Key turning node extraction [default: plain (paper), clearance-preserving (safenav)].
    #[arg(long, value_enum)]
    pub key_nodes: Option<KeyNodesArg>,
    /// Make cells closer to an obstacle than the robot radius impassable [default: safenav only].
    #[arg(long, value_name = "BOOL")]
    pub radius_limit: Option<bool>,
    /// Stop the search after this many expansions.
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<usize>,
    /// Stop the search after this many milliseconds.
    #[arg(long, value_name = "MS")]
    pub deadline_ms: Option<f64>,
    /// Seed of the stochastic planners (rrt, ant-colony).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// RRT: largest step from the nearest tree node, metres [default: 0.4].
    #[arg(long, value_name = "M")]
    pub step_size: Option<f64>,
    /// RRT: probability of sampling the goal [default: 0.1].
    #[arg(long, value_name = "P")]
    pub goal_bias: Option<f64>,
    /// RRT: samples before giving up [default: 20000].
    #[arg(long, value_name = "N")]
    pub max_iterations: Option<usize>,
    /// RRT: a node this close to the goal connects to it, metres [default: 0.4].
    #[arg(long, value_name = "M")]
    pub goal_tolerance: Option<f64>,
    /// RRT: greedy shortcut of the tree path (not in the paper).
    #[arg(long)]
    pub shortcut: bool,
    /// Ant colony: ants per round [default: 20].
    #[arg(long, value_name = "N")]
    pub ants: Option<usize>,
    /// Ant colony: rounds [default: 50].
    #[arg(long, value_name = "N")]
    pub iterations: Option<usize>,
    /// Ant colony: pheromone exponent alpha [default: 1].
    #[arg(long, value_name = "X")]
    pub alpha: Option<f64>,
    /// Ant colony: heuristic exponent beta [default: 5].
    #[arg(long, value_name = "X")]
    pub beta: Option<f64>,
    /// Ant colony: evaporation rate rho in (0, 1] [default: 0.3].
    #[arg(long, value_name = "X")]
    pub evaporation: Option<f64>,
    /// Ant colony: deposit Q, in cells [default: 10].
    #[arg(long, value_name = "X")]
    pub deposit: Option<f64>,
    /// Ant colony: keep the ants' detours (no detour removal before the deposit).
    #[arg(long)]
    pub keep_detours: bool,
    /// Ant colony: elitist weight e on the best path so far (0 = plain Ant System) [default: 0].
    #[arg(long, value_name = "X")]
    pub elitist: Option<f64>,
}

impl PlannerArgs {
    /// The chosen planner, or the command's default.
    pub fn kind(&self, default: PlannerKind) -> PlannerKind {
        self.planner.unwrap_or(default)
    }

    pub fn profile(&self) -> Profile {
        self.profile.into()
    }

    /// The planner's parameters: the profile's defaults, then every option given.
    pub fn params(
        &self,
        kind: PlannerKind,
        default_l_m: f64,
        default_radius_m: f64,
    ) -> Result<GridPlannerParams> {
        let profile = self.profile();
        let mut p = match kind {
            PlannerKind::Astar => GridPlannerParams::traditional(profile),
            PlannerKind::ImprovedAstar => GridPlannerParams::improved(profile),
            PlannerKind::Rrt | PlannerKind::AntColony => {
                bail!("--planner {} is not a grid A* planner here", kind.name())
            }
        };
        p.safety_distance_m = self.safety_distance.unwrap_or(default_l_m);
        p.robot_radius_m = self.robot_radius.unwrap_or(default_radius_m);
        if let Some(h) = self.heuristic {
            p.heuristic = match h {
                HeuristicArg::Euclidean => Heuristic::Euclidean,
                HeuristicArg::Octile => Heuristic::Octile,
            };
        }
        p.allow_corner_cutting = self.corner_cutting;
        let matrix_opts = self.weight_a.is_some()
            || self.window_d.is_some()
            || self.safety_cost.is_some()
            || self.safety_check.is_some();
        if let Some(sm) = p.safety_matrix.as_mut() {
            sm.weight_a = self.weight_a.or(sm.weight_a);
            sm.window_d = self.window_d.or(sm.window_d);
            if let Some(c) = self.safety_cost {
                sm.cost = match c {
                    SafetyCostArg::Priority => SafetyCost::Priority,
                    SafetyCostArg::Accumulated => SafetyCost::Accumulated,
                };
            }
            if let Some(c) = self.safety_check {
                sm.check = match c {
                    SafetyCheckArg::Corners => SafetyCheck::Corners,
                    SafetyCheckArg::Clearance => SafetyCheck::Clearance,
                };
            }
        } else if matrix_opts {
            bail!(
                "--weight-a, --window-d, --safety-cost and --safety-check apply to --planner improved-astar only"
            );
        }
        if let Some(k) = self.key_nodes {
            p.key_nodes = match k {
                KeyNodesArg::None => None,
                KeyNodesArg::Plain => Some(KeyNodeRule::Plain),
                KeyNodesArg::ClearancePreserving => Some(KeyNodeRule::ClearancePreserving),
            };
        }
        if let Some(r) = self.radius_limit {
            p.radius_limit = r;
        }
        p.budget.max_expansions = self.max_expansions;
        if let Some(ms) = self.deadline_ms {
            if !(ms.is_finite() && ms > 0.0) {
                bail!(
                    "--deadline-ms must be a finite number > 0, got {}",
                    safenav_io::num(ms)
                );
            }
            // `from_secs_f64` would panic past ~1.8e19 s: refuse instead.
            let deadline = Duration::try_from_secs_f64(ms / 1e3).map_err(|_| {
                anyhow::anyhow!("--deadline-ms {ms:e} is too large (at most about 1.8e22 ms)")
            })?;
            p.budget.deadline = Some(deadline);
        }
        Ok(p)
    }

    /// RRT parameters: the defaults, then every option given.
    pub fn rrt_params(&self) -> RrtParams {
        let d = RrtParams::default();
        RrtParams {
            step_size_m: self.step_size.unwrap_or(d.step_size_m),
            goal_bias: self.goal_bias.unwrap_or(d.goal_bias),
            max_iterations: self.max_iterations.unwrap_or(d.max_iterations),
            goal_tolerance_m: self.goal_tolerance.unwrap_or(d.goal_tolerance_m),
            seed: self.seed,
            shortcut: self.shortcut,
        }
    }

    /// Ant colony parameters: the defaults, then every option given.
    pub fn ant_colony_params(&self) -> AntColonyParams {
        let d = AntColonyParams::default();
        AntColonyParams {
            ants: self.ants.unwrap_or(d.ants),
            iterations: self.iterations.unwrap_or(d.iterations),
            alpha: self.alpha.unwrap_or(d.alpha),
            beta: self.beta.unwrap_or(d.beta),
            evaporation: self.evaporation.unwrap_or(d.evaporation),
            deposit: self.deposit.unwrap_or(d.deposit),
            initial_pheromone: d.initial_pheromone,
            elitist_weight: self.elitist.unwrap_or(d.elitist_weight),
            allow_corner_cutting: self.corner_cutting,
            remove_detours: !self.keep_detours,
            seed: self.seed,
        }
    }
}
