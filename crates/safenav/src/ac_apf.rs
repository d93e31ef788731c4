//! AC-APF (ref [20], the paper's second fusion baseline, section 5.1, Fig. 10(d), Tables 3-4):
//! an ant colony global path whose key turning nodes are the successive local goals of an
//! artificial potential field, as a simulator [`Controller`].
//!
//! The structure mirrors the fused navigator ([`crate::Navigator`]) so the comparison is about
//! the planners only: the global path is planned once on the known map ([`AntColony`], seeded
//! from the run's seed), its key turning nodes (plain rule) after the start are the local goals,
//! a local goal is passed within `waypoint_radius_m`, the exact start and goal replace the
//! first and last nodes' cell centres, unmapped static cells the sensor reports are added to
//! the known map (and its clearance) for the APF's repulsion, and moving obstacles are taken
//! where they are sensed. There is no replanning (the paper's AC-APF does not replan). In the
//! safenav profile the APF's speed is capped so the robot can stop at the final goal; the paper
//! profile leaves the cap out, as for the DWA.
//!
//! Per control period: O(1) exact clearance queries plus O(moving obstacles); an unmapped cell
//! costs one clearance recomputation, O(cells).

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::clearance::ClearanceMap;
use crate::fusion::{NavError, NavigatorParams};
use crate::geometry::{Point2, Pose2};
use crate::global::aco::{AntColony, AntColonyParams};
use crate::global::astar::SearchStatus;
use crate::global::plan::GlobalPlanner;
use crate::grid::{CellState, OccupancyGrid};
use crate::local::apf::{Apf, ApfParams};
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::local::robot::RobotState;
use crate::local::{LocalOutcome, LocalPlanner, LocalRequest};
use crate::profile::Profile;
use crate::sim::{ControlCommand, Controller, Sensed, StepInfo};

/// The two planners' parameters of AC-APF (the robot, `L` and the waypoint radius come from
/// [`NavigatorParams`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AcApfParams {
    /// The ant colony (its `seed` seeds the global plan).
    pub ant_colony: AntColonyParams,
    /// The potential field.
    pub apf: ApfParams,
}

impl AcApfParams {
    /// The defaults for a run: the ant colony seeded with `seed` (the run's seed), the APF's
    /// control period equal to the navigator's (`params.dwa.control_period_s`, the period the
    /// simulator calls the controller with).
    pub fn for_run(params: &NavigatorParams, seed: u64) -> Self {
        let mut p = Self::default();
        p.ant_colony.seed = seed;
        p.apf.control_period_s = params.dwa.control_period_s;
        p
    }
}

/// The AC-APF navigator (see the module docs).
pub struct AcApfNavigator {
    params: NavigatorParams,
    ac_apf: AcApfParams,
    known: OccupancyGrid,
    clearance: ClearanceMap,
    /// The local goals: the key turning nodes (start first), the exact goal last.
    waypoints: Vec<Point2>,
    goal_index: usize,
    goal: Point2,
    apf: Apf,
    dynamic: Vec<DynamicObstacle>,
    global_planning_time: Duration,
}

impl AcApfNavigator {
    /// Plans the ant colony path from `start` to `goal` on `map`.
    ///
    /// `params.algorithm` is not consulted (this is always AC-APF); `params.limits`,
    /// `params.waypoint_radius_m` and `params.profile` are.
    pub fn new(
        map: &OccupancyGrid,
        start: Pose2,
        goal: Point2,
        params: NavigatorParams,
        ac_apf: AcApfParams,
    ) -> Result<Self, NavError> {
        if !(params.waypoint_radius_m.is_finite() && params.waypoint_radius_m > 0.0) {
            return Err(NavError::InvalidParameter {
                name: "waypoint_radius_m",
                reason: format!(
                    "must be a finite number > 0, got {}",
                    params.waypoint_radius_m
                ),
            });
        }
        let apf = Apf::new(params.limits, ac_apf.apf)?;
        let t0 = Instant::now();
        let outside = |name: &'static str, p: Point2| NavError::InvalidParameter {
            name,
            reason: format!("({}, {}) m is outside the map", p.x, p.y),
        };
        let from = start.position();
        let start_cell = map
            .cell_from_world(from)
            .ok_or_else(|| outside("start", from))?;
        let goal_cell = map
            .cell_from_world(goal)
            .ok_or_else(|| outside("goal", goal))?;
        let clearance = ClearanceMap::new(map);
        let mut colony = AntColony::with_clearance(
            map,
            clearance.clone(),
            ac_apf.ant_colony,
            params.limits.radius_m,
        )?;
        let plan = colony.plan(start_cell, goal_cell)?;
        if !plan.found() {
            return Err(NavError::NoGlobalPath {
                status: match plan.status {
                    SearchStatus::NoPath => "no path",
                    _ => "budget exhausted",
                },
            });
        }
        let mut waypoints = plan.waypoints;
        if let Some(first) = waypoints.first_mut() {
            *first = from;
        }
        if waypoints.len() < 2 {
            waypoints.push(goal);
        }
        if let Some(last) = waypoints.last_mut() {
            *last = goal;
        }
        Ok(Self {
            params,
            ac_apf,
            known: map.clone(),
            clearance,
            waypoints,
            goal_index: 1,
            goal,
            apf,
            dynamic: Vec::new(),
            global_planning_time: t0.elapsed(),
        })
    }

    /// The local goals (world metres), the start first.
    pub fn waypoints(&self) -> &[Point2] {
        &self.waypoints
    }

    /// Wall-clock time of the global plan (the ant colony and the key node extraction).
    pub fn global_planning_time(&self) -> Duration {
        self.global_planning_time
    }

    /// Replans so far: always 0 (AC-APF plans once).
    pub fn replans(&self) -> usize {
        0
    }

    /// The navigator's parameters.
    pub fn params(&self) -> &NavigatorParams {
        &self.params
    }

    /// The ant colony and APF parameters.
    pub fn ac_apf_params(&self) -> &AcApfParams {
        &self.ac_apf
    }

    fn compute(
        &mut self,
        state: &RobotState,
        sensed: &Sensed<'_>,
    ) -> Result<ControlCommand, NavError> {
        if !sensed.new_static_cells.is_empty() {
            for &c in sensed.new_static_cells {
                let _ = self.known.set(c, CellState::Occupied);
            }
            self.clearance = ClearanceMap::new(&self.known);
        }
        self.dynamic.clear();
        self.dynamic
            .extend(sensed.moving.iter().map(|o| DynamicObstacle {
                shape: o.shape,
                position: o.position,
                velocity_m_s: o.velocity_m_s,
                // A sensed obstacle is there now (predicted futures appear later).
                appears_at_s: 0.0,
            }));
        let position = state.pose.position();
        while self.goal_index + 1 < self.waypoints.len()
            && position.distance(self.waypoints[self.goal_index]) < self.params.waypoint_radius_m
        {
            self.goal_index += 1;
        }
        let i = self.goal_index.min(self.waypoints.len().saturating_sub(1));
        let local_goal = self.waypoints.get(i).copied().unwrap_or(self.goal);
        let view = ObstacleView::new(&self.known, &self.clearance, &self.dynamic)?;
        let request = LocalRequest {
            state: *state,
            local_goal,
            view,
            weights: None,
            global_cost: None,
            braking_room_m: (self.params.profile == Profile::Safenav)
                .then(|| position.distance(self.goal)),
            dt_s: self.ac_apf.apf.control_period_s,
        };
        let c = self.apf.command(&request)?;
        Ok(ControlCommand {
            v_m_s: c.v_m_s,
            omega_rad_s: c.omega_rad_s,
            info: StepInfo {
                local_goal_index: Some(i),
                weight_mode: Some("apf".into()),
                compute_time: Duration::ZERO,
                predicted: Vec::new(),
                note: (c.outcome != LocalOutcome::Selected)
                    .then(|| "zero force (local minimum): stop and turn".to_string()),
            },
        })
    }
}

impl Controller for AcApfNavigator {
    fn control(&mut self, _t_s: f64, state: &RobotState, sensed: &Sensed<'_>) -> ControlCommand {
        let t0 = Instant::now();
        let mut command = match self.compute(state, sensed) {
            Ok(c) => c,
            // Never drive on an error: stop, and say why.
            Err(e) => {
                let mut c = ControlCommand::new(0.0, 0.0);
                c.info.note = Some(format!("navigator error: {e}"));
                c
            }
        };
        command.info.compute_time = t0.elapsed();
        command
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fusion::{NavAlgorithm, Navigator};
    use crate::grid::Cell;
    use crate::local::LocalError;
    use crate::sim::{SimConfig, SimOutcome, World, simulate};

    fn params() -> NavigatorParams {
        NavigatorParams::paper_simulation(NavAlgorithm::AcApf, Profile::Safenav)
    }

    /// 20 x 20 cells of 0.2 m with a wall across the middle and a 4-cell opening on the right.
    fn map() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::new(0.0, 0.0)).unwrap();
        for x in 0..14 {
            g.set(Cell::new(x, 10), CellState::Occupied).unwrap();
        }
        g
    }

    #[test]
    fn reaches_the_goal_through_an_opening() {
        let grid = map();
        let start = Pose2::new(0.5, 0.5, 0.0);
        let goal = Point2::new(0.7, 3.5);
        let run = |seed| {
            let mut nav = AcApfNavigator::new(
                &grid,
                start,
                goal,
                params(),
                AcApfParams::for_run(&params(), seed),
            )
            .unwrap();
            assert_eq!(nav.waypoints().first(), Some(&start.position()));
            assert_eq!(nav.waypoints().last(), Some(&goal));
            let world = World::new(grid.clone(), vec![]).unwrap();
            let config = SimConfig {
                robot_radius_m: 0.05,
                ..SimConfig::default()
            };
            let r = simulate(&world, &grid, start, goal, &config, &mut nav).unwrap();
            (r.outcome, nav.waypoints().to_vec())
        };
        let (outcome, waypoints) = run(1);
        assert!(matches!(outcome, SimOutcome::Reached { .. }), "{outcome:?}");
        assert_eq!(run(1), (outcome, waypoints));
    }

    #[test]
    fn refusals_are_errors_not_panics() {
        let grid = map();
        let start = Pose2::new(0.5, 0.5, 0.0);
        // The fused navigator does not run AC-APF.
        assert!(matches!(
            Navigator::new(&grid, start, Point2::new(0.7, 3.5), params()),
            Err(NavError::InvalidParameter {
                name: "algorithm",
                ..
            })
        ));
        let ac = AcApfParams::default();
        assert!(matches!(
            AcApfNavigator::new(&grid, start, Point2::new(9.0, 1.0), params(), ac),
            Err(NavError::InvalidParameter { name: "goal", .. })
        ));
        assert!(matches!(
            AcApfNavigator::new(&grid, start, Point2::new(1.1, 2.1), params(), ac),
            Err(NavError::Plan(
                crate::global::plan::PlanError::GoalBlocked { .. }
            ))
        ));
        // A goal walled off completely: no global path, reported.
        let mut closed = grid.clone();
        for x in 14..20 {
            closed.set(Cell::new(x, 10), CellState::Occupied).unwrap();
        }
        assert!(matches!(
            AcApfNavigator::new(&closed, start, Point2::new(0.7, 3.5), params(), ac),
            Err(NavError::NoGlobalPath { status: "no path" })
        ));
        let mut bad = ac;
        bad.ant_colony.ants = 0;
        assert!(matches!(
            AcApfNavigator::new(&grid, start, Point2::new(0.7, 3.5), params(), bad),
            Err(NavError::Plan(
                crate::global::plan::PlanError::InvalidParameter { name: "ants", .. }
            ))
        ));
        let mut bad = ac;
        bad.apf.heading_gain = f64::NAN;
        assert!(matches!(
            AcApfNavigator::new(&grid, start, Point2::new(0.7, 3.5), params(), bad),
            Err(NavError::Local(LocalError::InvalidParameter {
                name: "heading_gain",
                ..
            }))
        ));
    }
}
