//! Moving obstacles: closed-form ping-pong motion, and validation of worlds.

use safenav::{
    Cell, CellState, MovingObstacle, ObstacleShape, OccupancyGrid, Point2, SimError, World,
    point_segment_distance, with_unmapped_obstacles,
};

fn close(a: Point2, b: Point2) -> bool {
    a.distance(b) < 1e-12
}

/// From (0, 0) to (2, 0) at 0.5 m/s: at `to` after 4 s, back at `from` after 8 s.
fn horizontal(phase_m: f64) -> MovingObstacle {
    MovingObstacle::new(
        ObstacleShape::cell_square(0.2),
        Point2::new(0.0, 0.0),
        Point2::new(2.0, 0.0),
        0.5,
        phase_m,
    )
    .unwrap()
}

#[test]
fn position_bounces_at_hand_computed_times() {
    let o = horizontal(0.0);
    let at = |t: f64| o.position_at(t);
    assert!(close(at(0.0), Point2::new(0.0, 0.0)));
    assert!(close(at(1.0), Point2::new(0.5, 0.0)));
    assert!(close(at(3.0), Point2::new(1.5, 0.0)));
    assert!(close(at(4.0), Point2::new(2.0, 0.0))); // the far end
    assert!(close(at(5.0), Point2::new(1.5, 0.0))); // coming back
    assert!(close(at(7.5), Point2::new(0.25, 0.0)));
    assert!(close(at(8.0), Point2::new(0.0, 0.0))); // home
    assert!(close(at(9.0), Point2::new(0.5, 0.0))); // out again
    assert!(close(at(-1.0), Point2::new(0.5, 0.0))); // before t = 0: the same fold
    assert_eq!(o.period_s(), 8.0);

    // Velocities: forward, then backward; right after the bounce at the bounce instant.
    assert!(close(o.velocity_at(1.0), Point2::new(0.5, 0.0)));
    assert!(close(o.velocity_at(5.0), Point2::new(-0.5, 0.0)));
    assert!(close(o.velocity_at(4.0), Point2::new(-0.5, 0.0)));
    assert!(close(o.velocity_at(8.0), Point2::new(0.5, 0.0)));

    // A phase of 1 m: starts in the middle heading to `to`, bounces at t = 2 s.
    let o = horizontal(1.0);
    assert!(close(o.position_at(0.0), Point2::new(1.0, 0.0)));
    assert!(close(o.position_at(2.0), Point2::new(2.0, 0.0)));
    assert!(close(o.position_at(3.0), Point2::new(1.5, 0.0)));
    // A phase of 3 m (past `to`): starts at 1 m from `to`, heading back.
    let o = horizontal(3.0);
    assert!(close(o.position_at(0.0), Point2::new(1.0, 0.0)));
    assert!(close(o.velocity_at(0.0), Point2::new(-0.5, 0.0)));
    // A negative phase counts backwards: -0.5 m is 0.5 m from `from`, heading to it.
    let o = horizontal(-0.5);
    assert!(close(o.position_at(0.0), Point2::new(0.5, 0.0)));
    assert!(close(o.velocity_at(0.0), Point2::new(-0.5, 0.0)));
    assert!(close(o.position_at(1.0), Point2::new(0.0, 0.0)));
    assert!(close(o.position_at(2.0), Point2::new(0.5, 0.0)));
}

#[test]
fn diagonal_segment_and_no_drift_over_long_times() {
    let o = MovingObstacle::new(
        ObstacleShape::Disc { radius_m: 0.1 },
        Point2::new(1.0, 1.0),
        Point2::new(4.0, 5.0), // length 5
        2.0,
        0.0,
    )
    .unwrap();
    // 1 s: 2 m along (0.6, 0.8).
    assert!(close(o.position_at(1.0), Point2::new(2.2, 2.6)));
    assert!(close(o.velocity_at(1.0), Point2::new(1.2, 1.6)));
    // 3 s: 6 m = to, then 1 m back.
    assert!(close(o.position_at(3.0), Point2::new(3.4, 4.2)));
    assert!(close(o.velocity_at(3.0), Point2::new(-1.2, -1.6)));
    // 10^6 periods later, the same place (closed form: no accumulated drift).
    let t = 5.0 * 1e6 + 1.0;
    assert!(o.position_at(t).distance(Point2::new(2.2, 2.6)) < 1e-9);
}

#[test]
fn never_leaves_its_segment_and_is_continuous() {
    let shapes = [
        ObstacleShape::Square { half_side_m: 0.1 },
        ObstacleShape::Disc { radius_m: 0.3 },
    ];
    for (i, shape) in shapes.into_iter().enumerate() {
        let from = Point2::new(0.3, -1.0);
        let to = Point2::new(-0.7, 2.5);
        let speed = 0.37 + i as f64;
        let o = MovingObstacle::new(shape, from, to, speed, 0.81).unwrap();
        let h = 1e-3;
        let mut prev = o.position_at(-5.0);
        let mut t = -5.0;
        while t < 60.0 {
            t += h;
            let p = o.position_at(t);
            assert!(p.is_finite());
            assert!(
                point_segment_distance(p, from, to) < 1e-12,
                "off at t = {t}"
            );
            assert!(p.x >= to.x - 1e-12 && p.x <= from.x + 1e-12);
            assert!(p.y >= from.y - 1e-12 && p.y <= to.y + 1e-12);
            // Lipschitz with the speed: continuous, and never faster than it.
            assert!(
                p.distance(prev) <= speed * h * (1.0 + 1e-9) + 1e-12,
                "jump at t = {t}"
            );
            // Away from bounces the velocity is the derivative of the position.
            let v = o.velocity_at(t);
            assert!((v.x.hypot(v.y) - speed).abs() < 1e-9);
            prev = p;
        }
        // Derivative check far from any bounce (at t = 0.5 s at most 1.5 m of the 3.6 m travelled).
        let (t0, dt) = (0.5, 1e-6);
        let d = o.position_at(t0 + dt);
        let p = o.position_at(t0);
        let v = o.velocity_at(t0);
        assert!(((d.x - p.x) / dt - v.x).abs() < 1e-6);
        assert!(((d.y - p.y) / dt - v.y).abs() < 1e-6);
    }
}

#[test]
fn bad_obstacles_are_refused_with_the_field_named() {
    let sq = ObstacleShape::cell_square(0.2);
    let (a, b) = (Point2::new(0.0, 0.0), Point2::new(1.0, 0.0));
    let name = |r: Result<MovingObstacle, SimError>| match r {
        Err(SimError::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(
        name(MovingObstacle::new(sq, a, b, f64::NAN, 0.0)),
        "speed_m_s"
    );
    assert_eq!(name(MovingObstacle::new(sq, a, b, -0.1, 0.0)), "speed_m_s");
    assert_eq!(
        name(MovingObstacle::new(sq, a, b, f64::INFINITY, 0.0)),
        "speed_m_s"
    );
    assert_eq!(
        name(MovingObstacle::new(sq, a, b, 0.1, f64::NAN)),
        "phase_m"
    );
    assert_eq!(
        name(MovingObstacle::new(
            sq,
            Point2::new(f64::NAN, 0.0),
            b,
            0.1,
            0.0
        )),
        "from"
    );
    assert_eq!(
        name(MovingObstacle::new(
            sq,
            a,
            Point2::new(0.0, f64::INFINITY),
            0.1,
            0.0
        )),
        "to"
    );
    assert_eq!(
        name(MovingObstacle::new(
            ObstacleShape::Square { half_side_m: -0.1 },
            a,
            b,
            0.1,
            0.0
        )),
        "shape.half_side_m"
    );
    assert_eq!(
        name(MovingObstacle::new(
            ObstacleShape::Disc { radius_m: 0.0 },
            a,
            b,
            0.1,
            0.0
        )),
        "shape.radius_m"
    );

    // World::new names the index and the field of a bad obstacle (public fields bypass `new`).
    let grid = OccupancyGrid::new(10, 10, 0.2, Point2::default()).unwrap();
    let good = MovingObstacle::new(sq, a, b, 0.1, 0.0).unwrap();
    let mut bad = good;
    bad.speed_m_s = f64::NAN;
    match World::new(grid.clone(), vec![good, bad]) {
        Err(SimError::InvalidObstacle { index, field, .. }) => {
            assert_eq!((index, field), (1, "speed_m_s"));
        }
        other => panic!("expected InvalidObstacle, got {other:?}"),
    }
    let world = World::new(grid, vec![good]).unwrap();
    assert_eq!(world.moving().len(), 1);
    assert_eq!(
        world.obstacle_positions_at(2.0),
        vec![Point2::new(0.2, 0.0)]
    );
}

#[test]
fn unmapped_obstacles_only_in_the_truth() {
    let map = OccupancyGrid::new(5, 4, 0.5, Point2::new(-1.0, -1.0)).unwrap();
    let truth = with_unmapped_obstacles(&map, &[Cell::new(2, 1), Cell::new(4, 3)]).unwrap();
    assert_eq!(truth.count(CellState::Occupied), 2);
    assert_eq!(map.count(CellState::Occupied), 0);
    let world = World::new(truth, vec![]).unwrap();
    // Cell (2, 1) spans x [0, 0.5], y [-0.5, 0]: its clearance is in the world's clearance map.
    let c = world
        .truth_clearance()
        .point_clearance_m(Point2::new(0.25, 0.5));
    assert!((c - 0.5).abs() < 1e-12, "{c}");
    match with_unmapped_obstacles(&map, &[Cell::new(0, 4)]) {
        Err(SimError::CellOutOfBounds { cell, .. }) => assert_eq!(cell, Cell::new(0, 4)),
        other => panic!("expected CellOutOfBounds, got {other:?}"),
    }
}
