//! Sensing: unmapped obstacles are reported once, when within range, and remembered; moving
//! obstacles are snapshots of those within range.

use safenav::testing::Sensor;
use safenav::{
    Cell, CellState, ControlCommand, Controller, MovingObstacle, ObstacleShape, OccupancyGrid,
    Point2, Pose2, RobotState, Sensed, SimConfig, SimError, SimOutcome, World, simulate,
    with_unmapped_obstacles,
};

const RES: f64 = 0.2;

fn open_map(w: usize, h: usize) -> OccupancyGrid {
    OccupancyGrid::new(w, h, RES, Point2::default()).unwrap()
}

/// The unmapped cell (15, 14): x in [3.0, 3.2], y in [2.8, 3.0].
const HIDDEN: Cell = Cell::new(15, 14);

#[test]
fn an_unmapped_cell_is_reported_once_within_range_and_remembered() {
    let mut map = open_map(30, 20);
    map.set(Cell::new(2, 2), CellState::Occupied).unwrap(); // mapped: never "new"
    map.set(Cell::new(3, 3), CellState::Occupied).unwrap(); // mapped, but free in the truth
    let mut truth = with_unmapped_obstacles(&map, &[HIDDEN]).unwrap();
    truth.set(Cell::new(3, 3), CellState::Free).unwrap();
    let mut s = Sensor::new(&map, &truth, 1.0).unwrap();
    assert_eq!(s.unseen_count(), 1);
    let mut new = Vec::new();
    // Square 1.063 m away: out of range.
    assert_eq!(s.sense_static(Point2::new(2.2, 2.1), &mut new), 0);
    assert!(!s.known_map().is_blocked(HIDDEN));
    // 0.922 m away: seen.
    assert_eq!(s.sense_static(Point2::new(2.4, 2.1), &mut new), 1);
    assert_eq!(new, vec![HIDDEN]);
    assert!(s.known_map().is_blocked(HIDDEN));
    // Seen once only, and remembered out of range.
    assert_eq!(s.sense_static(Point2::new(2.5, 2.1), &mut new), 0);
    assert_eq!(s.sense_static(Point2::new(5.5, 0.5), &mut new), 0);
    assert_eq!(new, vec![HIDDEN]);
    assert!(s.known_map().is_blocked(HIDDEN));
    assert_eq!(s.seen_cells(), &[HIDDEN]);
    assert_eq!(s.unseen_count(), 0);
    // Only obstacles are learned: the mapped cell that is free in truth stays blocked.
    assert!(s.known_map().is_blocked(Cell::new(3, 3)));
    assert!(s.known_map().is_blocked(Cell::new(2, 2)));
}

#[test]
fn a_square_exactly_at_the_range_is_seen() {
    // Quarter-metre cells, so every distance below is exact in binary.
    let map = OccupancyGrid::new(24, 16, 0.25, Point2::default()).unwrap();
    let cell = Cell::new(12, 11); // x in [3.0, 3.25], y in [2.75, 3.0]
    let truth = with_unmapped_obstacles(&map, &[cell]).unwrap();
    let mut s = Sensor::new(&map, &truth, 1.0).unwrap();
    let mut new = Vec::new();
    // Straight below the square's bottom edge by a hair more than the range, then exactly it.
    assert_eq!(s.sense_static(Point2::new(3.125, 1.75 - 1e-9), &mut new), 0);
    assert_eq!(s.sense_static(Point2::new(3.125, 1.75), &mut new), 1);
    // Diagonally: the corner (3.0, 2.75) at exactly 1.25 m (a 3-4-5 triangle).
    let mut s = Sensor::new(&map, &truth, 1.25).unwrap();
    assert_eq!(s.sense_static(Point2::new(2.25 - 1e-9, 1.75), &mut new), 0);
    assert_eq!(s.sense_static(Point2::new(2.25, 1.75), &mut new), 1);
}

#[test]
fn infinite_range_sees_everything_at_once() {
    let map = open_map(30, 20);
    let cells = [Cell::new(0, 0), HIDDEN, Cell::new(29, 19)];
    let truth = with_unmapped_obstacles(&map, &cells).unwrap();
    let mut s = Sensor::new(&map, &truth, f64::INFINITY).unwrap();
    let mut new = Vec::new();
    assert_eq!(s.sense_static(Point2::new(1.0, 1.0), &mut new), 3);
    assert_eq!(new, cells.to_vec()); // row-major order
}

#[test]
fn bad_sensors_are_refused() {
    let map = open_map(30, 20);
    assert!(matches!(
        Sensor::new(&map, &map, -1.0),
        Err(SimError::InvalidParameter {
            name: "sensor_range_m",
            ..
        })
    ));
    assert!(matches!(
        Sensor::new(&map, &map, f64::NAN),
        Err(SimError::InvalidParameter {
            name: "sensor_range_m",
            ..
        })
    ));
    let other = OccupancyGrid::new(30, 20, 0.25, Point2::default()).unwrap();
    assert!(matches!(
        Sensor::new(&map, &other, 1.0),
        Err(SimError::MapMismatch {
            field: "resolution_m",
            ..
        })
    ));
    let shifted = OccupancyGrid::new(30, 20, RES, Point2::new(0.0, 1.0)).unwrap();
    assert!(matches!(
        Sensor::new(&map, &shifted, 1.0),
        Err(SimError::MapMismatch {
            field: "origin.y",
            ..
        })
    ));
}

/// What the controller was told at one call.
struct Entry {
    x: f64,
    new_cells: Vec<Cell>,
    knows_hidden: bool,
}

/// Drives straight and logs what it is told at each call.
struct Logger {
    log: Vec<Entry>,
    /// Every cell it was told of so far: its own knowledge of the static world.
    seen: Vec<Cell>,
}

impl Controller for Logger {
    fn control(&mut self, state: &RobotState, sensed: &Sensed<'_>, _dt_s: f64) -> ControlCommand {
        self.seen.extend_from_slice(sensed.new_static_cells);
        self.log.push(Entry {
            x: state.pose.x,
            new_cells: sensed.new_static_cells.to_vec(),
            knows_hidden: self.seen.contains(&HIDDEN),
        });
        ControlCommand::new(0.5, 0.0)
    }
}

#[test]
fn the_controller_is_told_each_new_cell_once_and_the_knowledge_persists() {
    let map = open_map(30, 20);
    let truth = with_unmapped_obstacles(&map, &[HIDDEN]).unwrap();
    let world = World::new(truth, vec![]).unwrap();
    // Sensing every 0.1 s step, control every 0.3 s: cells seen between calls wait for the next.
    let cfg = SimConfig {
        control_period_s: 0.3,
        sensor_range_m: 1.0,
        robot_radius_m: 0.1,
        stuck_after_s: f64::INFINITY,
        ..SimConfig::default()
    };
    let mut c = Logger {
        log: vec![],
        seen: vec![],
    };
    let r = simulate(
        &world,
        &map,
        Pose2::new(0.5, 2.1, 0.0),
        Point2::new(5.5, 2.1),
        &cfg,
        &mut c,
    )
    .unwrap();
    assert!(
        matches!(r.outcome, SimOutcome::Reached { .. }),
        "{:?}",
        r.outcome
    );
    assert_eq!(r.discovered_cells, vec![HIDDEN]);
    let reports: Vec<usize> = (0..c.log.len())
        .filter(|&i| !c.log[i].new_cells.is_empty())
        .collect();
    assert_eq!(reports.len(), 1, "reported at calls {reports:?}");
    let i = reports[0];
    assert_eq!(c.log[i].new_cells, vec![HIDDEN]);
    // In range from x = 3.0 - sqrt(1 - 0.7^2) = 2.286 m on.
    let x_in = 3.0 - (1.0f64 - 0.49).sqrt();
    assert!(c.log[i].x >= x_in - 1e-9, "reported at x = {}", c.log[i].x);
    assert!(c.log[i - 1].x < x_in);
    // Unknown before, known from then on, also once out of range again (x > 3.2 + 0.714).
    assert!(c.log[..i].iter().all(|e| !e.knows_hidden));
    assert!(c.log[i..].iter().all(|e| e.knows_hidden));
    assert!(c.log.iter().any(|e| e.x > 4.0 && e.knows_hidden));
}

#[test]
fn moving_obstacles_are_snapshots_of_those_within_range() {
    let map = open_map(30, 20);
    let near = MovingObstacle::new(
        ObstacleShape::cell_square(RES),
        Point2::new(2.0, 0.5),
        Point2::new(2.0, 3.5),
        0.3,
        0.0,
    )
    .unwrap();
    let far = MovingObstacle::new(
        ObstacleShape::Disc { radius_m: 0.2 },
        Point2::new(5.5, 3.5),
        Point2::new(5.5, 0.5),
        0.2,
        1.0,
    )
    .unwrap();
    let world = World::new(map.clone(), vec![near, far]).unwrap();
    let s = Sensor::new(&map, world.truth(), 1.5).unwrap();
    let robot = Point2::new(1.0, 1.0);
    let seen = s.sense_moving(&world, robot, 1.0);
    assert_eq!(seen.len(), 1);
    assert_eq!(seen[0].id, 0);
    assert_eq!(seen[0].shape, near.shape);
    assert_eq!(seen[0].position, near.position_at(1.0));
    assert_eq!(seen[0].velocity_m_s, near.velocity_at(1.0));
    // 8 s later the near square is at y = 2.9, 2.0 m from the robot: out.
    let seen = s.sense_moving(&world, robot, 8.0);
    assert!(seen.is_empty(), "{seen:?}");
    // From far away only the disc is in range.
    let seen = s.sense_moving(&world, Point2::new(4.5, 2.0), 0.0);
    assert_eq!(seen.iter().map(|o| o.id).collect::<Vec<_>>(), vec![1]);
}
