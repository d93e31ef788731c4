//! Unit tests of the DWA's choice among its samples in the safenav profile: easing a reverse,
//! the evasion's approach speed, following a receding obstacle, and blind bets.

use super::tests::{ask, room};
use super::*;
use crate::geometry::Point2;
use crate::local::obstacles::{DynamicObstacle, ObstacleView};
use crate::profile::Profile;
use crate::shape::ObstacleShape;

/// A square obstacle 0.2 m across at `(x, y)` moving at `(ux, uy)`, there now.
fn obstacle(x: f64, y: f64, ux: f64, uy: f64, hypothetical: bool) -> DynamicObstacle {
    DynamicObstacle {
        shape: ObstacleShape::Square { half_side_m: 0.1 },
        position: Point2::new(x, y),
        velocity_m_s: Point2::new(ux, uy),
        appears_at_s: 0.0,
        vanishes_at_s: f64::INFINITY,
        hypothetical,
    }
}

#[test]
fn a_reversing_robot_eases_its_reverse_when_that_is_safe() {
    // An open room, the robot backing at -0.2 m/s toward a goal behind it: every sample of its
    // window reverses, and driving on backwards scores best on velocity and progress.
    let (g, c) = room(None);
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let limits = RobotLimits::paper_simulation().with_profile(Profile::Safenav);
    let s = RobotState::new(Pose2::new(2.0, 2.0, 0.0), -0.2, 0.0);
    let goal = Point2::new(0.8, 2.0);
    let progress = |p: Point2| p.distance(goal);
    for (escape_only, eases) in [(true, true), (false, false)] {
        let params = DwaParams {
            reverse_only_to_escape: escape_only,
            ..DwaParams::paper_simulation()
        };
        let mut dwa = Dwa::new(limits, params).unwrap();
        let cmd = ask(
            &mut dwa,
            &s,
            goal,
            &view,
            Weights::paper(),
            Some(&progress),
            None,
        )
        .unwrap();
        assert!(dwa.last_samples().iter().all(|x| x.v_m_s < 0.0));
        assert_eq!(cmd.v_m_s > -0.2 + 1e-9, eases, "{escape_only}: {cmd:?}");
        assert_eq!(dwa.last_cycle().tier, Some(if escape_only { 2 } else { 0 }));
    }
}

#[test]
fn approach_speed_is_the_velocity_toward_the_nearest_moving_obstacle() {
    let at = |x: f64, y: f64, hypothetical: bool| obstacle(x, y, -0.2, 0.0, hypothetical);
    let state = RobotState::new(Pose2::new(0.0, 0.0, 0.0), 0.1, 0.0);
    let (g, c) = room(None);
    let view = ObstacleView::new(&g, &c, &[]).unwrap();
    let mut dwa = Dwa::new(
        RobotLimits::paper_simulation(),
        DwaParams::paper_simulation(),
    )
    .unwrap();
    let goal = Point2::new(3.0, 2.0);
    ask(&mut dwa, &state, goal, &view, Weights::paper(), None, None).unwrap();
    let record = dwa.last_samples()[0];
    let s = |v: f64, w: f64| SampleEvaluation {
        v_m_s: v,
        omega_rad_s: w,
        ..record
    };
    let ahead = [at(1.0, 0.0, false), at(0.0, 3.0, false)];
    assert!((approach_speed_m_s(&state, &ahead, 0.1, &s(0.1, 0.0)) - 0.1).abs() < 1e-12);
    assert!((approach_speed_m_s(&state, &ahead, 0.1, &s(-0.1, 0.0)) + 0.1).abs() < 1e-12);
    // Turning away over the period lowers it (cos of half the turn).
    let turning = approach_speed_m_s(&state, &ahead, 0.1, &s(0.1, 1.0));
    assert!((turning - 0.1 * 0.05f64.cos()).abs() < 1e-12);
    // Beside the robot: 0; hypothetical images and no obstacle at all: 0 too.
    let beside = [at(0.0, 1.0, false)];
    assert!(approach_speed_m_s(&state, &beside, 0.1, &s(0.1, 0.0)).abs() < 1e-12);
    assert_eq!(
        approach_speed_m_s(&state, &[at(1.0, 0.0, true)], 0.1, &s(0.1, 0.0)),
        0.0
    );
    assert_eq!(approach_speed_m_s(&state, &[], 0.1, &s(0.1, 0.0)), 0.0);
}

#[test]
fn following_is_behind_an_obstacle_receding_ahead_with_an_unseen_end() {
    // The hypothetical image of an obstacle at (x, y) moving at u: at its position, reversed.
    let image = |x: f64, y: f64, ux: f64, uy: f64, hypothetical: bool| {
        obstacle(x, y, -ux, -uy, hypothetical)
    };
    let state = RobotState::new(Pose2::new(0.0, 0.0, 0.0), 0.25, 0.0);
    // Ahead, receding the robot's way: following.
    assert!(following_receding(
        &state,
        &[image(0.8, 0.0, 0.25, 0.0, true)]
    ));
    assert!(following_receding(
        &state,
        &[image(0.8, 0.3, 0.2, 0.1, true)]
    ));
    // Not a possible turn-back (its end was seen), coming toward the robot, crossing the
    // robot's way, or behind it: not following.
    assert!(!following_receding(
        &state,
        &[image(0.8, 0.0, 0.25, 0.0, false)]
    ));
    assert!(!following_receding(
        &state,
        &[image(0.8, 0.0, -0.25, 0.0, true)]
    ));
    assert!(!following_receding(
        &state,
        &[image(0.8, 0.0, 0.0, 0.25, true)]
    ));
    assert!(!following_receding(
        &state,
        &[image(-0.8, 0.0, 0.25, 0.0, true)]
    ));
    assert!(!following_receding(&state, &[]));
}

#[test]
fn a_blind_bet_on_driving_on_ranks_after_braking_safely() {
    // Soak seed 1 run 320 at 4.9 s, moved into the room: the robot drives at 0.42 m/s toward an
    // obstacle 0.5 m ahead and 0.19 m to its right that has just turned at its near end and comes
    // down across the robot's way at 0.11 m/s toward an end never seen (so it may also turn back
    // at any moment: its hypothetical image). Braking now stops short of its lane, safely;
    // driving on passes in front of it only on the hardest turn, and braking from there would
    // meet it while still moving, as would braking after holding that turn longer.
    let (g, c) = room(None);
    let state = RobotState::new(Pose2::new(3.0, 2.0, (-177.0f64).to_radians()), 0.40, 0.122);
    let (ox, oy, ux, uy) = (2.486, 2.193, -0.0285, -0.1039);
    let moving = [
        obstacle(ox, oy, ux, uy, false),
        obstacle(ox, oy, -ux, -uy, true),
    ];
    let view = ObstacleView::new(&g, &c, &moving).unwrap();
    let goal = Point2::new(1.3, 0.9);
    let limits = RobotLimits::paper_simulation().with_profile(Profile::Safenav);
    for blind in [true, false] {
        let params = DwaParams {
            brake_before_blind_bets: blind,
            ..DwaParams::paper_simulation()
        };
        let mut dwa = Dwa::new(limits, params).unwrap();
        let cmd = ask(&mut dwa, &state, goal, &view, Weights::paper(), None, None).unwrap();
        let samples = dwa.last_samples();
        // The one way to drive on: admissible, not safe to brake from, met while braking.
        let bets: Vec<_> = samples.iter().filter(|s| s.admissible).collect();
        assert_eq!(bets.len(), 1, "{blind}");
        let bet = bets[0];
        assert!(!bet.passive_safe && !bet.meets_turn_back);
        assert!(bet.passive_contact_s < 0.1 + bet.v_m_s / limits.linear_decel_m_s2);
        assert_eq!(bet.blind_bet, blind);
        assert!(
            samples
                .iter()
                .any(|s| s.passive_safe && s.static_admissible)
        );
        let chosen = samples
            .iter()
            .find(|s| s.v_m_s == cmd.v_m_s && s.omega_rad_s == cmd.omega_rad_s)
            .unwrap();
        if blind {
            // Brakes safely (met if held: an evasion, class 5).
            assert!(chosen.passive_safe && cmd.v_m_s < state.v_m_s, "{cmd:?}");
            assert_eq!(cmd.outcome, LocalOutcome::Evading);
            assert_eq!(dwa.last_cycle().tier, Some(5));
        } else {
            // The old ranking drives on into the race.
            assert!(std::ptr::eq(chosen, bet), "{cmd:?}");
            assert_eq!(dwa.last_cycle().tier, Some(4));
        }
    }
}
