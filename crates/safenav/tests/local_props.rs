//! The DWA against its own contract: commands inside `V_m ∩ V_d`, trajectories that are eq 8
//! step by step, determinism, no NaN, admissibility and `D` checked against exact geometry, and
//! closed-loop behaviour in a room.

use proptest::prelude::*;
use safenav::{
    Admissibility, Cell, CellState, ClearanceMap, Dwa, DwaParams, DynamicObstacle, LocalOutcome,
    LocalPlanner, LocalRequest, ObstacleShape, ObstacleTerm, ObstacleView, OccupancyGrid, Point2,
    Pose2, Profile, RobotLimits, RobotState, Sampling, Weights, step, wrap_angle,
};

#[path = "common/dwa_ask.rs"]
mod dwa_ask;
use dwa_ask::ask;

fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
    (4usize..16, 4usize..16, 0.1f64..0.4, 0u32..30).prop_flat_map(|(w, h, r, density)| {
        proptest::collection::vec(0u32..100, w * h).prop_map(move |v| {
            let cells = v
                .into_iter()
                .map(|x| {
                    if x < density {
                        CellState::Occupied
                    } else {
                        CellState::Free
                    }
                })
                .collect();
            OccupancyGrid::from_cells(w, h, r, Point2::new(-0.7, 0.3), cells).unwrap()
        })
    })
}

fn random_limits() -> impl Strategy<Value = RobotLimits> {
    (
        0.1f64..1.5,
        prop_oneof![Just(0.0), -0.5f64..0.0],
        0.1f64..1.5,
        (0.1f64..2.0, 0.1f64..2.0, 0.2f64..3.0),
        0.01f64..0.2,
    )
        .prop_map(|(vmax, vmin, wmax, (acc, dec, wacc), radius)| RobotLimits {
            max_speed_m_s: vmax,
            min_speed_m_s: vmin,
            max_angular_speed_rad_s: wmax,
            linear_accel_m_s2: acc,
            linear_decel_m_s2: dec,
            angular_accel_rad_s2: wacc,
            radius_m: radius,
            clearance_margin_m: 0.0,
        })
}

#[derive(Debug, Clone)]
struct Case {
    grid: OccupancyGrid,
    limits: RobotLimits,
    params: DwaParams,
    /// Position and goal as fractions of the map; velocity as fractions of the limits.
    pos: (f64, f64),
    yaw: f64,
    vel: (f64, f64),
    goal: Option<(f64, f64)>,
    dynamic: Vec<DynamicObstacle>,
    final_goal: Option<f64>,
    global: bool,
}

fn random_case() -> impl Strategy<Value = Case> {
    (
        random_grid(),
        random_limits(),
        (
            prop_oneof![
                Just(Sampling::Counts {
                    v_samples: 4,
                    omega_samples: 5
                }),
                Just(Sampling::Counts {
                    v_samples: 1,
                    omega_samples: 3
                }),
                (0.02f64..0.2, 0.02f64..0.3).prop_map(|(a, b)| Sampling::Resolution {
                    v_res_m_s: a,
                    omega_res_rad_s: b
                }),
            ],
            0.05f64..0.3,
            0.2f64..2.0,
            0.05f64..0.3,
            prop_oneof![Just(Profile::Paper), Just(Profile::Safenav)],
        ),
        (
            (0.0f64..1.0, 0.0f64..1.0),
            -7.0f64..7.0,
            (0.0f64..1.0, -1.0f64..1.0),
        ),
        proptest::option::of((0.0f64..1.0, 0.0f64..1.0)),
        proptest::collection::vec(
            (
                any::<bool>(),
                0.0f64..0.3,
                (0.0f64..1.0, 0.0f64..1.0),
                (-1.0f64..1.0, -1.0f64..1.0),
            ),
            0..3,
        ),
        (proptest::option::of(0.0f64..3.0), any::<bool>()),
    )
        .prop_map(
            |(
                grid,
                limits,
                (sampling, dt, horizon, period, profile),
                (pos, yaw, vel),
                goal,
                dyns,
                (final_goal, global),
            )| {
                let b = grid.bounds();
                let at = |f: (f64, f64)| {
                    Point2::new(
                        b.min.x + f.0 * (b.max.x - b.min.x),
                        b.min.y + f.1 * (b.max.y - b.min.y),
                    )
                };
                let dynamic = dyns
                    .into_iter()
                    .map(|(square, size, p, v)| DynamicObstacle {
                        shape: if square {
                            ObstacleShape::Square { half_side_m: size }
                        } else {
                            ObstacleShape::Disc { radius_m: size }
                        },
                        position: at(p),
                        velocity_m_s: Point2::new(v.0, v.1),
                        appears_at_s: 0.0,
                        vanishes_at_s: f64::INFINITY,
                        hypothetical: false,
                    })
                    .collect();
                let params = DwaParams {
                    sampling,
                    dt_s: dt,
                    horizon_s: horizon,
                    control_period_s: period,
                    ..DwaParams::paper_simulation()
                }
                .with_profile(profile);
                Case {
                    grid,
                    limits,
                    params,
                    pos,
                    yaw,
                    vel,
                    goal,
                    dynamic,
                    final_goal,
                    global,
                }
            },
        )
}

struct Setup {
    clearance: ClearanceMap,
    state: RobotState,
    goal: Point2,
}

fn setup(c: &Case) -> Setup {
    let b = c.grid.bounds();
    let p = Point2::new(
        b.min.x + c.pos.0 * (b.max.x - b.min.x),
        b.min.y + c.pos.1 * (b.max.y - b.min.y),
    );
    let l = &c.limits;
    let v = l.min_speed_m_s + c.vel.0 * (l.max_speed_m_s - l.min_speed_m_s);
    let w = c.vel.1 * l.max_angular_speed_rad_s;
    let state = RobotState::new(Pose2::new(p.x, p.y, c.yaw), v, w);
    // Without a goal fraction the goal is the robot's own position.
    let goal = c.goal.map_or(p, |g| {
        Point2::new(
            b.min.x + g.0 * (b.max.x - b.min.x),
            b.min.y + g.1 * (b.max.y - b.min.y),
        )
    });
    Setup {
        clearance: ClearanceMap::new(&c.grid),
        state,
        goal,
    }
}

/// Exact clearance of a step of the robot's centre (static squares, outside, dynamic obstacles
/// moving during the step).
fn step_clearance(
    view: &ObstacleView<'_>,
    a: Point2,
    b: Point2,
    t0: f64,
    t1: f64,
    predict: bool,
) -> f64 {
    let stat = view.clearance_map().segment_clearance_m(a, b);
    let (t0, t1) = if predict { (t0, t1) } else { (0.0, 0.0) };
    view.dynamic()
        .iter()
        .map(|o| o.distance_to_moving_point(a, t0, b, t1))
        .fold(stat, f64::min)
}

/// The `steps + 1` poses of eq 8 from `state` under `(v, ω)`.
fn predicted(state: &RobotState, v: f64, w: f64, dt: f64, steps: usize) -> Vec<RobotState> {
    let mut poses = vec![*state];
    for _ in 0..steps {
        poses.push(step(poses.last().unwrap(), v, w, dt));
    }
    poses
}

/// [`step_clearance`] of each step of `poses` (step k from `k dt` to `(k + 1) dt`).
fn step_clearances(
    view: &ObstacleView<'_>,
    poses: &[RobotState],
    dt: f64,
    predict: bool,
) -> Vec<f64> {
    poses
        .windows(2)
        .enumerate()
        .map(|(k, p)| {
            let (a, b) = (p[0].pose.position(), p[1].pose.position());
            step_clearance(view, a, b, k as f64 * dt, (k + 1) as f64 * dt, predict)
        })
        .collect()
}

/// The contact threshold on the centre path's clearance of the sample `(v, ω)` under eq 11's
/// reading `adm`.
fn contact_threshold(l: &RobotLimits, adm: Admissibility, v: f64, w: f64) -> f64 {
    match adm {
        Admissibility::Literal => {
            l.radius_m
                + (v * v / (2.0 * l.linear_decel_m_s2)).max(w * w / (2.0 * l.angular_accel_rad_s2))
        }
        Admissibility::BrakingArc => l.radius_m,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn commands_respect_the_window_eq_8_determinism_and_no_nan(case in random_case()) {
        let s = setup(&case);
        let view = ObstacleView::new(&case.grid, &s.clearance, &case.dynamic).unwrap();
        let mut dwa = Dwa::new(case.limits, case.params).unwrap();
        let steps = dwa.steps();
        let global = |p: Point2| p.distance(s.goal) + 0.5 * p.x.abs();
        let global: Option<&dyn Fn(Point2) -> f64> = if case.global { Some(&global) } else { None };
        let d = ask(&mut dwa, &s.state, s.goal, &view, Weights::paper(), global, case.final_goal)
            .unwrap();
        let (v, w) = (d.v_m_s, d.omega_rad_s);
        let window = case.limits.reachable_window(&s.state, case.params.control_period_s);
        prop_assert!(window.contains(v, w, 1e-9), "({v}, {w}) outside {window:?}");
        prop_assert!(case.limits.velocity_limits().contains(v, w, 1e-9));
        let dyn_window = case.limits.dynamic_window(s.state.v_m_s, s.state.omega_rad_s,
            case.params.control_period_s);
        prop_assert!(dyn_window.contains(v, w, 1e-9));
        if let (Some(g), true) = (case.final_goal, case.params.stop_at_goal) {
            let cap = (2.0 * case.limits.linear_decel_m_s2 * g).sqrt();
            // Capped unless braking cannot get under the cap within one period.
            prop_assert!(v.abs() <= cap + 1e-9 || v == window.v_min_m_s || v == window.v_max_m_s);
        }

        // Eq 8, step by step.
        let traj: Vec<Pose2> = dwa.predicted_trajectory().to_vec();
        prop_assert_eq!(traj.len(), steps + 1);
        prop_assert_eq!(traj[0], Pose2::new(s.state.pose.x, s.state.pose.y, wrap_angle(s.state.pose.yaw)));
        for k in 0..traj.len() - 1 {
            let next = step(&RobotState::new(traj[k], v, w), v, w, case.params.dt_s);
            prop_assert!((next.pose.x - traj[k + 1].x).abs() < 1e-9);
            prop_assert!((next.pose.y - traj[k + 1].y).abs() < 1e-9);
            prop_assert!(wrap_angle(next.pose.yaw - traj[k + 1].yaw).abs() < 1e-9);
        }

        // No NaN anywhere.
        prop_assert!(v.is_finite() && w.is_finite());
        prop_assert!(traj.iter().all(|p| p.x.is_finite() && p.y.is_finite() && p.yaw.is_finite()));
        if let Some(sc) = dwa.last_cycle().scores {
            for t in [sc.raw, sc.normalised] {
                prop_assert!(t.heading.is_finite() && t.velocity.is_finite());
                prop_assert!(t.obstacle.is_finite() && t.global.is_finite());
            }
            prop_assert!(sc.total.is_finite());
        }
        let outcome = d.outcome;
        let counts = (dwa.last_cycle().admissible_count, dwa.last_samples().len());
        let scores = dwa.last_cycle().scores;
        prop_assert_eq!(outcome != LocalOutcome::Selected, counts.0 == 0);
        if outcome == LocalOutcome::Evading {
            prop_assert!(case.params.dynamic_contact_inadmissible);
        }
        for x in dwa.last_samples() {
            prop_assert!(x.scores.total.is_finite() && x.scores.raw.obstacle.is_finite());
            prop_assert!(x.scores.raw.obstacle >= 0.0
                && x.scores.raw.obstacle <= case.params.obstacle_cap_m);
        }

        // Determinism: the same planner again, and a fresh one, decide identically.
        let first = dwa.last_samples().to_vec();
        for mut planner in [None, Some(Dwa::new(case.limits, case.params).unwrap())] {
            let p = planner.as_mut().unwrap_or(&mut dwa);
            let again = ask(p, &s.state, s.goal, &view, Weights::paper(), global, case.final_goal)
                .unwrap();
            prop_assert_eq!((again.v_m_s, again.omega_rad_s), (v, w));
            prop_assert_eq!(again.outcome, outcome);
            prop_assert_eq!((p.last_cycle().admissible_count, p.last_samples().len()), counts);
            prop_assert_eq!(p.last_cycle().scores, scores);
            prop_assert_eq!(p.predicted_trajectory(), &traj[..]);
            prop_assert_eq!(p.last_samples(), &first[..]);
        }
    }

    #[test]
    fn admissibility_and_obstacle_term_match_exact_geometry(case in random_case()) {
        let s = setup(&case);
        let view = ObstacleView::new(&case.grid, &s.clearance, &case.dynamic).unwrap();
        let mut dwa = Dwa::new(case.limits, case.params).unwrap();
        ask(&mut dwa, &s.state, s.goal, &view, Weights::paper(), None, None).unwrap();
        let l = &case.limits;
        let dt = case.params.dt_s;
        let predict = case.params.predict_dynamic_obstacles;
        for x in dwa.last_samples() {
            let (v, w) = (x.v_m_s, x.omega_rad_s);
            let poses = predicted(&s.state, v, w, dt, dwa.steps());
            let thr = contact_threshold(l, case.params.admissibility, v, w);
            let clear = step_clearances(&view, &poses, dt, predict);
            // (No margin is asked for: every step is searched.)
            prop_assert!(!x.contact_search_cut);
            // The first contact is the first step whose exact clearance is below the threshold
            // (a 1e-9 band absorbs the rounding of two different but exact computations).
            match x.first_contact_step {
                Some(k) => {
                    prop_assert!(clear[k] < thr + 1e-9, "step {k}: {} vs {thr}", clear[k]);
                    prop_assert!(clear[..k].iter().all(|&c| c >= thr - 1e-9));
                }
                None => prop_assert!(clear.iter().all(|&c| c >= thr - 1e-9),
                    "{:?} vs {thr}", clear),
            }
            prop_assert!(!x.dynamic_contact || x.first_contact_step.is_some());
            prop_assert!(!x.admissible || x.static_admissible);
            match (case.params.admissibility, x.first_contact_step) {
                (Admissibility::Literal, c) => prop_assert_eq!(x.admissible, c.is_none()),
                (Admissibility::BrakingArc, None) => prop_assert!(x.admissible),
                (Admissibility::BrakingArc, Some(k)) => {
                    // Held for one control period (and one step of slack), then braking; a contact with a moving
                    // obstacle is never admissible when the switch says so.
                    let d = k as f64 * v.abs() * dt;
                    let brakes = v.abs() * (case.params.control_period_s + dt)
                        + v * v / (2.0 * l.linear_decel_m_s2)
                        <= d
                        && w * w <= 2.0 * d * l.angular_accel_rad_s2;
                    let ok = brakes
                        && !(x.dynamic_contact && case.params.dynamic_contact_inadmissible);
                    prop_assert_eq!(x.admissible, ok);
                }
            }
            // D, safenav reading: the arc length before the first contact, capped at D_max.
            if case.params.obstacle_term == ObstacleTerm::ArcToContact {
                if x.admissible {
                    let want = x.first_contact_step.map_or(case.params.obstacle_cap_m, |k| {
                        (k as f64 * v.abs() * dt).min(case.params.obstacle_cap_m)
                    });
                    prop_assert!((x.scores.raw.obstacle - want).abs() < 1e-9,
                        "D {} vs arc {want}", x.scores.raw.obstacle);
                }
            // D, eq 16's reading: the exact smallest surface clearance at the predicted
            // positions, in [0, D_max].
            } else if x.admissible && x.first_contact_step.is_none() {
                let min = poses
                    .iter()
                    .enumerate()
                    .map(|(k, p)| view.clearance_m(p.pose.position(), if predict { k as f64 * dt } else { 0.0 }))
                    .fold(f64::INFINITY, f64::min);
                let want = (min - l.radius_m).clamp(0.0, case.params.obstacle_cap_m);
                prop_assert!((x.scores.raw.obstacle - want).abs() < 1e-9,
                    "D {} vs {want}", x.scores.raw.obstacle);
            } else {
                prop_assert_eq!(x.scores.raw.obstacle, 0.0);
            }
        }
    }

    /// Moving obstacles held where they are (not predicted, as the paper profile has them),
    /// placed beside the predicted paths of random samples about a threshold away (where the
    /// ω's shared bound, `held_clear_prefix`, must leave their steps to the traces): every
    /// sample's first contact is the exact first one. (It fails when that bound leaves out
    /// the spread of the ω's samples around its middle path: checked by mutation.)
    #[test]
    fn held_moving_obstacles_beside_the_paths_are_met_at_their_exact_step(
        case in random_case(),
        picks in proptest::collection::vec(
            (0.0f64..1.0, 0.0f64..1.0, 0.0f64..std::f64::consts::TAU, -0.05f64..0.1, 0.02f64..0.2),
            1..4,
        ),
    ) {
        let s = setup(&case);
        let params = DwaParams { predict_dynamic_obstacles: false, ..case.params };
        let (l, dt) = (&case.limits, params.dt_s);
        // The samples without moving obstacles first: where their paths go.
        let open = ObstacleView::new(&case.grid, &s.clearance, &[]).unwrap();
        let mut dwa = Dwa::new(case.limits, params).unwrap();
        ask(&mut dwa, &s.state, s.goal, &open, Weights::paper(), None, None).unwrap();
        let n = dwa.steps();
        let samples = dwa.last_samples().to_vec();
        let dynamic: Vec<DynamicObstacle> = picks
            .iter()
            .map(|&(fs, fk, dir, gap, radius_m)| {
                let x = &samples[((fs * samples.len() as f64) as usize).min(samples.len() - 1)];
                let poses = predicted(&s.state, x.v_m_s, x.omega_rad_s, dt, n);
                let p = poses[((fk * (n + 1) as f64) as usize).min(n)].pose.position();
                let thr = contact_threshold(l, params.admissibility, x.v_m_s, x.omega_rad_s);
                let d = (thr + radius_m + gap).max(0.0);
                DynamicObstacle {
                    shape: ObstacleShape::Disc { radius_m },
                    position: Point2::new(p.x + d * dir.cos(), p.y + d * dir.sin()),
                    velocity_m_s: Point2::new(0.3 * dir.sin(), -0.2),
                    appears_at_s: 0.0,
                    vanishes_at_s: f64::INFINITY,
                    hypothetical: false,
                }
            })
            .collect();
        let view = ObstacleView::new(&case.grid, &s.clearance, &dynamic).unwrap();
        ask(&mut dwa, &s.state, s.goal, &view, Weights::paper(), None, None).unwrap();
        for x in dwa.last_samples() {
            let (v, w) = (x.v_m_s, x.omega_rad_s);
            let clear = step_clearances(&view, &predicted(&s.state, v, w, dt, n), dt, false);
            let thr = contact_threshold(l, params.admissibility, v, w);
            match x.first_contact_step {
                Some(k) => {
                    prop_assert!(clear[k] < thr + 1e-9, "step {k}: {} vs {thr}", clear[k]);
                    prop_assert!(clear[..k].iter().all(|&c| c >= thr - 1e-9),
                        "a contact before step {k}: {:?} vs {thr}", clear);
                }
                None => prop_assert!(clear.iter().all(|&c| c >= thr - 1e-9),
                    "{:?} vs {thr}", clear),
            }
        }
    }

    /// With a margin kept (safenav), a contact after the margin's is looked for only before the
    /// first step that leaves room to brake: every sample whose search was cut has no contact
    /// before that step by exact geometry, is admissible, and meets no moving obstacle; every
    /// other sample's contact is exact.
    #[test]
    fn a_contact_search_cut_at_the_braking_step_misses_no_inadmissible_contact(
        case in random_case(),
        margin_m in 0.01f64..0.3,
    ) {
        let s = setup(&case);
        let view = ObstacleView::new(&case.grid, &s.clearance, &case.dynamic).unwrap();
        let params = case.params.with_profile(Profile::Safenav);
        let mut dwa = Dwa::new(case.limits, params).unwrap();
        let request = LocalRequest {
            state: s.state,
            local_goal: s.goal,
            view,
            weights: Some(Weights::paper()),
            global_cost: None,
            braking_room_m: None,
            dt_s: params.control_period_s,
            clearance_margin_m: Some(margin_m),
        };
        dwa.command(&request).unwrap();
        let (l, dt, n) = (&case.limits, params.dt_s, dwa.steps());
        for x in dwa.last_samples() {
            let (v, w) = (x.v_m_s, x.omega_rad_s);
            let clear = step_clearances(&view, &predicted(&s.state, v, w, dt, n), dt, true);
            let thr = l.radius_m;
            // Held one period, then braking, as the library's test is written (eq 11).
            let stop_arc = v.abs() * (params.control_period_s + dt)
                + v * v / (2.0 * l.linear_decel_m_s2);
            let brakes = |k: usize| {
                let d = k as f64 * (v.abs() * dt);
                stop_arc <= d && w * w <= 2.0 * d * l.angular_accel_rad_s2
            };
            let first = |band: f64| clear.iter().position(|&c| c < thr + band);
            if x.contact_search_cut {
                let braking_step = (0..=n).find(|&k| brakes(k));
                prop_assert!(braking_step.is_some_and(|k| k < n), "cut with no braking step");
                let k_brake = braking_step.unwrap();
                prop_assert_eq!(x.first_contact_step, None);
                prop_assert!(clear[..k_brake].iter().all(|&c| c >= thr - 1e-9),
                    "a contact before the braking step {k_brake}: {:?}", clear);
                prop_assert!(x.admissible && x.static_admissible && !x.dynamic_contact);
                // The true contact, where there is one, leaves room to brake.
                if let Some(k) = first(-1e-9) {
                    prop_assert!(brakes(k));
                }
            } else {
                match x.first_contact_step {
                    Some(k) => {
                        prop_assert!(clear[k] < thr + 1e-9, "step {k}: {} vs {thr}", clear[k]);
                        prop_assert!(clear[..k].iter().all(|&c| c >= thr - 1e-9));
                    }
                    None => prop_assert!(first(-1e-9).is_none(), "{:?} vs {thr}", clear),
                }
            }
        }
    }
}

/// A 4 m x 4 m room of 0.2 m cells, optionally with a wall.
fn room(wall: bool) -> (OccupancyGrid, ClearanceMap) {
    let mut g = OccupancyGrid::new(20, 20, 0.2, Point2::default()).unwrap();
    if wall {
        // x in [1.8, 2.2], y in [0.6, 3.4]: between start and goal, with passages above and
        // below.
        for x in 9..11 {
            for y in 3..17 {
                g.set(Cell::new(x, y), CellState::Occupied).unwrap();
            }
        }
    }
    let c = ClearanceMap::new(&g);
    (g, c)
}

/// What a closed-loop run did.
#[derive(Debug)]
struct Run {
    reached: bool,
    /// Smallest exact clearance of the swept path (m).
    min_clearance_m: f64,
    /// Length of the driven path (m).
    driven_m: f64,
    /// Simulated time (s).
    time_s: f64,
    /// Closest approach to the goal (m).
    closest_m: f64,
}

/// Drives the robot with the DWA for up to `seconds`, one command per control period applied
/// with eq 8.
fn drive(profile: Profile, wall: bool, start: Pose2, goal: Point2, seconds: f64) -> Run {
    let (g, c) = room(wall);
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let limits = RobotLimits::paper_simulation();
    let params = DwaParams::paper_simulation().with_profile(profile);
    let mut dwa = Dwa::new(limits, params).unwrap();
    let mut state = RobotState::new(start, 0.0, 0.0);
    let mut run = Run {
        reached: false,
        min_clearance_m: f64::INFINITY,
        driven_m: 0.0,
        time_s: 0.0,
        closest_m: f64::INFINITY,
    };
    let cycles = (seconds / params.control_period_s).round() as usize;
    for _ in 0..cycles {
        let dist = state.pose.position().distance(goal);
        run.closest_m = run.closest_m.min(dist);
        if dist < 0.1 {
            run.reached = true;
            return run;
        }
        let request = LocalRequest {
            state,
            local_goal: goal,
            view,
            weights: None,
            global_cost: None,
            braking_room_m: Some(dist),
            dt_s: params.control_period_s,
            clearance_margin_m: None,
        };
        let cmd = LocalPlanner::command(&mut dwa, &request).unwrap();
        assert!(cmd.v_m_s.is_finite() && cmd.omega_rad_s.is_finite());
        let next = step(&state, cmd.v_m_s, cmd.omega_rad_s, params.control_period_s);
        assert!(next.is_finite());
        let (a, b) = (state.pose.position(), next.pose.position());
        run.min_clearance_m = run.min_clearance_m.min(c.segment_clearance_m(a, b));
        run.driven_m += a.distance(b);
        run.time_s += params.control_period_s;
        state = next;
    }
    run.closest_m = run.closest_m.min(state.pose.position().distance(goal));
    run.reached = run.closest_m < 0.1;
    run
}

#[test]
fn reaches_a_goal_across_an_empty_room_without_touching() {
    let radius = RobotLimits::paper_simulation().radius_m;
    for (start, goal) in [
        (Pose2::new(0.5, 2.0, 0.0), Point2::new(3.5, 2.0)),
        (Pose2::new(0.6, 0.6, 1.0), Point2::new(2.72, 2.72)),
        (Pose2::new(3.4, 1.0, 3.0), Point2::new(0.4, 1.0)),
    ] {
        assert!((start.position().distance(goal) - 3.0).abs() < 0.01);
        let run = drive(Profile::Safenav, false, start, goal, 60.0);
        eprintln!("empty room {start:?} -> {goal:?}: {run:?}");
        assert!(run.reached, "from {start:?} to {goal:?}: {run:?}");
        assert!(run.min_clearance_m >= radius, "{run:?}");
        // No wild detours on the way: at most 50 % longer than the straight line.
        assert!(run.driven_m < 4.5, "{run:?}");
    }
}

#[test]
fn never_collides_with_a_wall_between_start_and_goal() {
    let radius = RobotLimits::paper_simulation().radius_m;
    for profile in Profile::ALL {
        for (start, goal) in [
            (Pose2::new(0.8, 2.0, 0.0), Point2::new(3.2, 2.0)),
            (Pose2::new(0.8, 1.0, 0.5), Point2::new(3.2, 3.0)),
        ] {
            let run = drive(profile, true, start, goal, 60.0);
            eprintln!("wall {profile} {start:?} -> {goal:?}: {run:?}");
            assert!(run.min_clearance_m >= radius, "{profile}: {run:?}");
            assert!(run.min_clearance_m.is_finite() && run.driven_m.is_finite());
        }
    }
}
