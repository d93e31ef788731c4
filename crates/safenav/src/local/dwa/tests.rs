//! Unit tests of the DWA: hand-computed windows, samples, scores and admissibility.

use super::window::{AxisSpec, sample_axis};
use super::*;
use crate::clearance::ClearanceMap;
use crate::geometry::Point2;
use crate::grid::OccupancyGrid;
use crate::local::dwa::score::{normalise_method_i, normalise_method_ii};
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

#[test]
fn both_samplers_include_zero_when_the_window_contains_it() {
    // Counts edge to edge over a symmetric window: 20 samples never hit 0 by themselves.
    let mut out = Vec::with_capacity(32);
    sample_axis(-0.2, 0.2, 0.0, AxisSpec::Count(20), 21, &mut out);
    assert_eq!(out.len(), 21, "{out:?}");
    assert!(out.contains(&0.0));
    assert!(out.windows(2).all(|w| w[0] < w[1]), "{out:?}");
    assert_eq!((out[0], out[20]), (-0.2, 0.2));
    // An odd count already has 0 (up to rounding, merged onto it): nothing added.
    sample_axis(-0.2, 0.2, 0.0, AxisSpec::Count(5), 6, &mut out);
    assert_eq!(out.len(), 5, "{out:?}");
    assert_eq!(out[2], 0.0);
    // A lattice anchored on an off-lattice current value (after a turn) gets 0 added.
    let res = 1f64.to_radians();
    sample_axis(-0.08, 0.09, 0.0123, AxisSpec::Resolution(res), 16, &mut out);
    assert!(out.contains(&0.0), "{out:?}");
    assert!(out.contains(&0.0123), "{out:?}");
    assert!(out.windows(2).all(|w| w[0] < w[1]), "{out:?}");
    assert!(out.len() <= 16);
    // Not inside the window: not added; an edge at 0 stays an edge.
    sample_axis(0.01, 0.05, 0.02, AxisSpec::Resolution(0.01), 16, &mut out);
    assert!(!out.contains(&0.0));
    sample_axis(0.0, 0.04, 0.02, AxisSpec::Resolution(0.01), 16, &mut out);
    assert_eq!(out.iter().filter(|&&x| x == 0.0).count(), 1);
    assert_eq!(out[0], 0.0);
}

#[test]
fn ros_preset_at_rest_with_the_goal_dead_ahead_drives_straight() {
    // Section 5.2's sampling: 20 ω samples edge to edge over [-0.2, 0.2] rad/s at rest. Before
    // ω = 0 was added, the best sample was ω = 0.2 / 19 = 0.0105 rad/s and the robot wobbled.
    let mut g = OccupancyGrid::new(40, 40, 0.1, Point2::default()).unwrap();
    g.set(crate::grid::Cell::new(0, 0), crate::grid::CellState::Free)
        .unwrap();
    let c = ClearanceMap::new(&g);
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let limits = RobotLimits::paper_ros_experiment();
    let mut dwa = Dwa::new(limits, DwaParams::paper_ros_experiment()).unwrap();
    let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.0, 0.0);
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
    assert_eq!(d.outcome, LocalOutcome::Selected);
    assert_eq!(d.omega_rad_s, 0.0);
    assert!(d.v_m_s > 0.0);
    // The same with resolution sampling, the robot turning off the lattice's zero.
    let params = DwaParams {
        sampling: Sampling::Resolution {
            v_res_m_s: 0.01,
            omega_res_rad_s: 0.03,
        },
        ..DwaParams::paper_ros_experiment()
    };
    let mut dwa = Dwa::new(limits, params).unwrap();
    let s = RobotState::new(Pose2::new(1.0, 2.0, 0.0), 0.3, 0.013);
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
    assert!(dwa.last_samples().iter().any(|x| x.omega_rad_s == 0.0));
}

#[test]
fn a_robot_that_may_reverse_samples_v_zero() {
    let (g, c) = room(None);
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let limits = RobotLimits {
        min_speed_m_s: -0.5,
        ..RobotLimits::paper_simulation()
    };
    for sampling in [
        Sampling::Counts {
            v_samples: 4,
            omega_samples: 4,
        },
        Sampling::Resolution {
            v_res_m_s: 0.03,
            omega_res_rad_s: 0.03,
        },
    ] {
        let params = DwaParams {
            sampling,
            ..DwaParams::paper_simulation()
        };
        let mut dwa = Dwa::new(limits, params).unwrap();
        // Creeping forward at 0.013 m/s: the window [-0.007, 0.033] m/s holds 0 inside.
        let s = RobotState::new(Pose2::new(2.0, 2.0, 0.0), 0.013, 0.0);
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
        let xs = dwa.last_samples();
        assert!(xs.iter().any(|x| x.v_m_s == 0.0), "{sampling:?}");
        assert!(xs.iter().any(|x| x.omega_rad_s == 0.0), "{sampling:?}");
    }
}

/// A 20 x 20 map of 0.2 m cells (4 m x 4 m) with column `wall_x` occupied on rows 5..15.
pub(super) fn room(wall_x: Option<usize>) -> (OccupancyGrid, ClearanceMap) {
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
pub(super) fn ask(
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
        clearance_margin_m: None,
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
    // The clearance reading of D scores the touching trajectory 0.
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
fn headings_are_computed_for_the_scored_samples_only() {
    // A wall 1.2 m ahead at 0.3 m/s, the literal reading of eq 11: some samples are admissible,
    // some are not.
    let (g, c) = room(Some(10));
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let params = DwaParams::paper_simulation().with_profile(Profile::Paper);
    let mut dwa = Dwa::new(RobotLimits::paper_simulation(), params).unwrap();
    let s = RobotState::new(Pose2::new(0.8, 2.0, 0.3), 0.3, 0.0);
    let goal = Point2::new(3.0, 1.0);
    ask(&mut dwa, &s, goal, &view, Weights::paper(), None, None).unwrap();
    let xs = dwa.last_samples();
    let n_ok = xs.iter().filter(|x| x.admissible).count();
    assert!(n_ok > 0 && n_ok < xs.len(), "{n_ok} of {}", xs.len());
    for x in xs {
        if !x.admissible {
            // Outside the scored class (every switch off: the admissible set), not computed.
            assert_eq!(x.scores.raw.heading, 0.0);
            assert_eq!(x.scores.total, 0.0);
            continue;
        }
        // The end pose stepped independently (eq 8), and eq 13 at it.
        let mut st = s;
        for _ in 0..dwa.steps() {
            st = crate::step(&st, x.v_m_s, x.omega_rad_s, params.dt_s);
        }
        let bearing = (goal.y - st.pose.y).atan2(goal.x - st.pose.x);
        let h = std::f64::consts::PI - crate::geometry::wrap_angle(bearing - st.pose.yaw).abs();
        assert!((x.scores.raw.heading - h).abs() < 1e-9, "{x:?} {h}");
    }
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
    // Sized for 0.1 s: 8 v samples (0.04 m/s wide at 0.01: 5 lattice points, 2 edges, the
    // zero) x 14 ω samples (10° at 1°).
    let bound = dwa.max_axis.0 * dwa.max_axis.1;
    assert_eq!(bound, 8 * 14);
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
            clearance_margin_m: None,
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
            clearance_margin_m: None,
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
