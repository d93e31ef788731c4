//! Turning a scenario into a simulation run: the world (map + unmapped and moving obstacles),
//! the simulator's configuration and the navigator's parameters, from the scenario's presets and
//! overrides. No I/O: this is the glue between the file format and the library.

use safenav::{
    Cell, DwaParams, GlobalChoice, GlobalPlanner, GridPlanner, GridPlannerParams, MovingObstacle,
    NavAlgorithm, NavError, Navigator, NavigatorParams, Point2, Profile, RandomObstacleParams,
    RobotLimits, Sampling, SimConfig, SimError, SimResult, World, random_moving_obstacles,
    simulate, with_unmapped_obstacles,
};

use crate::scenario::{RobotPreset, Scenario};

/// Why a scenario could not be run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The navigator could not be built (e.g. no global path).
    #[error("{scenario}: {source}")]
    Nav {
        /// The scenario's name.
        scenario: String,
        /// The cause.
        source: NavError,
    },
    /// The simulator refused its inputs.
    #[error("{scenario}: {source}")]
    Sim {
        /// The scenario's name.
        scenario: String,
        /// The cause.
        source: SimError,
    },
}

/// Options of one run that are not part of the scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// The algorithm.
    pub algorithm: NavAlgorithm,
    /// The reading of the paper.
    pub profile: Profile,
    /// Seed of the random moving obstacles.
    pub seed: u64,
    /// Leave out every moving obstacle (explicit and random).
    pub static_only: bool,
}

/// Everything a run needs, built from a scenario.
#[derive(Debug)]
pub struct PreparedRun {
    /// The true world.
    pub world: World,
    /// The simulator's configuration.
    pub config: SimConfig,
    /// The navigator's parameters.
    pub params: NavigatorParams,
    /// The moving obstacles (explicit, then random).
    pub moving: Vec<MovingObstacle>,
}

/// The robot limits and DWA parameters of the scenario's preset, with its overrides.
pub fn robot_and_dwa(s: &Scenario, profile: Profile) -> (RobotLimits, DwaParams) {
    let (mut limits, mut dwa) = match s.robot.preset {
        RobotPreset::PaperSimulation => (
            RobotLimits::paper_simulation(),
            DwaParams::paper_simulation(),
        ),
        RobotPreset::PaperRosExperiment => (
            RobotLimits::paper_ros_experiment(),
            DwaParams::paper_ros_experiment(),
        ),
    };
    limits.radius_m = s.robot_radius_m;
    if let Some(v) = s.robot.max_speed_m_s {
        limits.max_speed_m_s = v;
    }
    if let Some(w) = s.robot.max_omega_deg_s {
        limits.max_angular_speed_rad_s = w.to_radians();
    }
    if let Some(a) = s.robot.accel_m_s2 {
        limits.linear_accel_m_s2 = a;
        limits.linear_decel_m_s2 = a;
    }
    if let Some(a) = s.robot.omega_accel_deg_s2 {
        limits.angular_accel_rad_s2 = a.to_radians();
    }
    // The profile's reverse speed and margin follow the preset's (overridden) top speed.
    limits = limits.with_profile(profile);
    if let Some(v) = s.robot.min_speed_m_s {
        limits.min_speed_m_s = v;
    }
    if let Some(m) = s.robot.clearance_margin_m {
        limits.clearance_margin_m = m;
    }
    dwa = dwa.with_profile(profile);
    let o = &s.dwa;
    if o.v_resolution_m_s.is_some() || o.omega_resolution_deg_s.is_some() {
        let (v0, w0) = match dwa.sampling {
            Sampling::Resolution {
                v_res_m_s,
                omega_res_rad_s,
            } => (v_res_m_s, omega_res_rad_s),
            Sampling::Counts { .. } => (0.01, 1f64.to_radians()),
        };
        dwa.sampling = Sampling::Resolution {
            v_res_m_s: o.v_resolution_m_s.unwrap_or(v0),
            omega_res_rad_s: o.omega_resolution_deg_s.map_or(w0, f64::to_radians),
        };
    }
    if let Some(v) = o.dt_s {
        dwa.dt_s = v;
    }
    if let Some(v) = o.predict_s {
        dwa.horizon_s = v;
    }
    if let Some(v) = o.alpha {
        dwa.weights.heading = v;
    }
    if let Some(v) = o.beta {
        dwa.weights.velocity = v;
    }
    if let Some(v) = o.gamma {
        dwa.weights.obstacle = v;
    }
    if let Some(v) = o.eta {
        dwa.weights.global = v;
    }
    if let Some(v) = o.d_max_m {
        dwa.obstacle_cap_m = v;
    }
    (limits, dwa)
}

/// The improved A* path (safenav profile) that random moving obstacles are placed across, so
/// that every algorithm of a comparison meets the same obstacles.
fn reference_path(s: &Scenario) -> Vec<Point2> {
    let mut p = GridPlannerParams::improved(Profile::Safenav);
    p.safety_distance_m = s.safety_distance_m;
    p.robot_radius_m = s.robot_radius_m;
    let straight = vec![s.start.position(), s.goal];
    let Ok(mut planner) = GridPlanner::new("reference", &s.map.grid, p) else {
        return straight;
    };
    match planner.plan(s.start_cell, s.goal_cell) {
        Ok(plan) if plan.found() => plan.waypoints,
        _ => straight,
    }
}

/// Builds the world, configuration and parameters of `scenario` for `options`.
pub fn prepare_run(s: &Scenario, options: &RunOptions) -> Result<PreparedRun, RunError> {
    let sim_err = |source| RunError::Sim {
        scenario: s.name.clone(),
        source,
    };
    let (limits, dwa) = robot_and_dwa(s, options.profile);
    let mut params = NavigatorParams::preset(options.algorithm, options.profile);
    params.limits = limits;
    // A stochastic global planner is seeded with the run's seed: a run is deterministic per seed.
    if let GlobalChoice::AntColony(colony) = &mut params.global {
        colony.seed = options.seed;
    }
    params.dwa = dwa;
    params.safety_distance_m = s.safety_distance_m;
    if let Some(u) = &mut params.unknown_space {
        u.blank_map = s.map_blank;
    }
    if let Some(r) = s.simulation.waypoint_radius_m {
        params.waypoint_radius_m = r;
    }
    let mut config = SimConfig {
        robot_radius_m: s.robot_radius_m,
        max_speed_m_s: limits.max_speed_m_s,
        max_omega_rad_s: limits.max_angular_speed_rad_s,
        control_period_s: dwa.control_period_s,
        ..SimConfig::default()
    };
    if let Some(v) = s.simulation.dt_s {
        config.dt_s = v;
    }
    if config.control_period_s < config.dt_s {
        config.control_period_s = config.dt_s;
    }
    if let Some(v) = s.simulation.max_time_s {
        config.max_time_s = v;
    }
    if let Some(v) = s.simulation.sensor_range_m {
        config.sensor_range_m = v;
    }
    if let Some(v) = s.simulation.goal_tolerance_m {
        config.goal_tolerance_m = v;
    }
    // The navigator stops where the simulator counts the goal as reached.
    params.goal_tolerance_m = config.goal_tolerance_m;
    if let Some(v) = s.simulation.stuck_after_s {
        config.stuck_after_s = v;
    }
    // Near misses are counted against the margin the robot keeps.
    config.clearance_margin_m = limits.clearance_margin_m;
    let mut moving = Vec::new();
    if !options.static_only {
        moving.extend(s.moving_obstacles.iter().copied());
        if s.random_moving_obstacles > 0 {
            let path = reference_path(s);
            let random = random_moving_obstacles(
                s.random_moving_obstacles,
                options.seed,
                &s.map.grid,
                &path,
                &RandomObstacleParams::default(),
            )
            .map_err(sim_err)?;
            moving.extend(random);
        }
    }
    let cells: Vec<Cell> = s.unmapped_cells.clone();
    let truth = with_unmapped_obstacles(&s.map.grid, &cells).map_err(sim_err)?;
    let world = World::new(truth, moving.clone()).map_err(sim_err)?;
    Ok(PreparedRun {
        world,
        config,
        params,
        moving,
    })
}

/// A finished run: the simulator's result and what the navigator planned.
#[derive(Debug)]
pub struct RunOutput {
    /// The simulation.
    pub result: SimResult,
    /// The global path's waypoints at the end of the run (start first), world metres.
    pub waypoints: Vec<Point2>,
    /// Global planning time (ms), initial plan and replans.
    pub global_planning_ms: f64,
    /// How many times the navigator replanned.
    pub replans: usize,
    /// The prepared inputs.
    pub prepared: PreparedRun,
}

/// Runs `scenario` with `options` on one [`Navigator`] (every algorithm is a preset of it; a
/// stochastic global planner is seeded with `options.seed`, so a run is deterministic per seed).
pub fn run_scenario(s: &Scenario, options: &RunOptions) -> Result<RunOutput, RunError> {
    let prepared = prepare_run(s, options)?;
    let mut nav =
        Navigator::new(&s.map.grid, s.start, s.goal, prepared.params).map_err(|source| {
            RunError::Nav {
                scenario: s.name.clone(),
                source,
            }
        })?;
    let result = simulate(
        &prepared.world,
        &s.map.grid,
        s.start,
        s.goal,
        &prepared.config,
        &mut nav,
    )
    .map_err(|source| RunError::Sim {
        scenario: s.name.clone(),
        source,
    })?;
    Ok(RunOutput {
        result,
        waypoints: nav.waypoints().to_vec(),
        global_planning_ms: nav.global_planning_time().as_secs_f64() * 1e3,
        replans: nav.replans(),
        prepared,
    })
}
