//! `sensor_msgs/LaserScan` -> world points in the map frame, split into returns off walls the
//! map already shows and returns the map lacks.
//!
//! Readings:
//! - A range that is NaN, infinite, below `range_min` or at/above `range_max` is no return
//!   (REP-117: inf = nothing within range, NaN = invalid) and is skipped, counted.
//! - The scanner sits at the robot's centre, its +x along the robot's heading, plus an optional
//!   forward offset (`scan_offset_x_m` in the config); the scan is placed at the newest pose
//!   (at 10 Hz and 0.6 m/s, 6 cm of motion between a scan and a pose is within a cell or two,
//!   and the wall tolerance below absorbs it).
//! - A return "hits a known wall" when the cell it falls in, or one of its 8 neighbours, is
//!   blocked in the known map: a beam stops ON the wall's face, which lies on a cell border, so
//!   rounding can put the point in the free cell next to it.
//! - Returns outside the map are dropped: nothing can be learned there.

use safenav::{Cell, OccupancyGrid, Point2, Pose2};

use crate::error::{InputError, finite};
use crate::msgs::sensor_msgs;

/// One scan in the map frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScanPoints {
    /// Returns on obstacles the known map shows (walls).
    pub on_known: Vec<Point2>,
    /// Returns inside the map on cells the known map shows free: new static obstacles or
    /// moving ones, told apart by the tracker.
    pub new: Vec<Point2>,
    /// Ranges skipped as NaN, inf, or outside `[range_min, range_max)`.
    pub skipped: usize,
    /// Returns outside the map.
    pub outside: usize,
    /// For a scan that covers a full turn: the radius (m) around the robot's centre within
    /// which every direction was seen free (the nearest return, `range_max` for a beam that
    /// returned nothing, 0 for an invalid one, less the scanner's offset from the centre);
    /// `None` for a partial scan. The navigator clears unknown cells within it.
    pub clear_within_m: Option<f64>,
    /// Every beam as the segment it saw free: from the scanner to a cell short of its return
    /// (to `range_max` for a beam that returned nothing; none for an invalid beam).
    pub free_segments: Vec<(Point2, Point2)>,
}

/// True when `p` is in or next to a blocked cell of `known`.
pub fn near_known_obstacle(known: &OccupancyGrid, p: Point2) -> bool {
    let Some(c) = known.cell_from_world(p) else {
        return true;
    };
    let (cx, cy) = (c.x as i64, c.y as i64);
    for dy in -1..=1 {
        for dx in -1..=1 {
            if !known.is_free_signed(cx + dx, cy + dy) {
                return true;
            }
        }
    }
    false
}

/// The points of `scan` taken at `robot` (map frame), classified against `known`.
pub fn scan_points(
    scan: &sensor_msgs::LaserScan,
    robot: Pose2,
    scan_offset_x_m: f64,
    known: &OccupancyGrid,
) -> Result<ScanPoints, InputError> {
    let angle_min = finite("scan", "angle_min", f64::from(scan.angle_min))?;
    let inc = finite("scan", "angle_increment", f64::from(scan.angle_increment))?;
    let range_min = finite("scan", "range_min", f64::from(scan.range_min))?;
    let range_max = f64::from(scan.range_max);
    if range_max.is_nan() {
        return Err(InputError::NotFinite {
            topic: "scan",
            field: "range_max",
            value: range_max,
        });
    }
    // A beam stops on a wall's face, a cell border: a cell short of the return is seen free.
    let cell_m = known.resolution_m();
    let (s, c) = robot.yaw.sin_cos();
    let origin = Point2::new(robot.x + c * scan_offset_x_m, robot.y + s * scan_offset_x_m);
    let mut out = ScanPoints::default();
    // Seen free in every direction up to here (m, from the scanner).
    let mut free_m = f64::INFINITY;
    for (i, &r) in scan.ranges.iter().enumerate() {
        let r = f64::from(r);
        if !r.is_finite() || r < range_min || r >= range_max {
            out.skipped += 1;
            // REP-117: +inf (or a reading at/after range_max) is "nothing within range"; NaN
            // or a reading below range_min says nothing.
            let nothing = r == f64::INFINITY || (r.is_finite() && r >= range_max);
            free_m = free_m.min(if nothing { range_max } else { 0.0 });
            if nothing && range_max.is_finite() {
                let a = robot.yaw + angle_min + inc * i as f64;
                out.free_segments
                    .push((origin, beam_point(origin, a, range_max - cell_m)));
            }
            continue;
        }
        free_m = free_m.min(r);
        let a = robot.yaw + angle_min + inc * i as f64;
        if r > cell_m {
            out.free_segments
                .push((origin, beam_point(origin, a, r - cell_m)));
        }
        let p = beam_point(origin, a, r);
        if known.cell_from_world(p).is_none() {
            out.outside += 1;
        } else if near_known_obstacle(known, p) {
            out.on_known.push(p);
        } else {
            out.new.push(p);
        }
    }
    let n = scan.ranges.len() as f64;
    let full_turn = inc.abs() * n >= std::f64::consts::TAU - 0.5 * inc.abs();
    if full_turn && free_m.is_finite() {
        out.clear_within_m = Some((free_m - scan_offset_x_m.abs()).max(0.0));
    }
    Ok(out)
}

/// The point `range_m` from `origin` along `angle_rad`.
fn beam_point(origin: Point2, angle_rad: f64, range_m: f64) -> Point2 {
    Point2::new(
        origin.x + range_m * angle_rad.cos(),
        origin.y + range_m * angle_rad.sin(),
    )
}

/// The distinct cells of `known` that `points` fall in, in first-seen order.
pub fn cells_of(known: &OccupancyGrid, points: &[Point2]) -> Vec<Cell> {
    let mut cells: Vec<Cell> = Vec::new();
    for &p in points {
        if let Some(c) = known.cell_from_world(p)
            && !cells.contains(&c)
        {
            cells.push(c);
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use safenav::CellState;

    /// A 4 m x 4 m room of 0.1 m cells with walls on the border.
    fn room() -> OccupancyGrid {
        let mut g = OccupancyGrid::new(40, 40, 0.1, Point2::new(0.0, 0.0)).unwrap();
        for i in 0..40 {
            for c in [
                Cell::new(i, 0),
                Cell::new(i, 39),
                Cell::new(0, i),
                Cell::new(39, i),
            ] {
                g.set(c, CellState::Occupied).unwrap();
            }
        }
        g
    }

    fn scan(ranges: Vec<f32>) -> sensor_msgs::LaserScan {
        let n = ranges.len();
        sensor_msgs::LaserScan {
            angle_min: 0.0,
            angle_max: std::f32::consts::TAU * (n as f32 - 1.0) / n as f32,
            angle_increment: std::f32::consts::TAU / n as f32,
            range_min: 0.05,
            range_max: 3.5,
            ranges,
            ..Default::default()
        }
    }

    #[test]
    fn wall_returns_and_new_returns_are_told_apart() {
        let g = room();
        // Robot at the centre facing +x: beam 0 hits the east wall face at x = 3.9 (1.9 m),
        // beam 1 (90°) sees something at 1.0 m that the map lacks.
        let s = scan(vec![1.9, 1.0, f32::NAN, f32::INFINITY]);
        let p = scan_points(&s, Pose2::new(2.0, 2.0, 0.0), 0.0, &g).unwrap();
        assert_eq!(p.on_known.len(), 1);
        assert_eq!(p.new.len(), 1);
        assert!(
            p.new[0].distance(Point2::new(2.0, 3.0)) < 1e-6,
            "{:?}",
            p.new
        );
        assert_eq!(p.skipped, 2);
    }

    #[test]
    fn a_full_turn_scan_clears_the_disc_to_its_nearest_return_and_a_partial_one_nothing() {
        let g = room();
        let at = Pose2::new(2.0, 2.0, 0.0);
        // Nearest return 1.2 m; inf is "nothing within range" (range_max 3.5).
        let s = scan(vec![1.9, 1.2, f32::INFINITY, 1.5]);
        let p = scan_points(&s, at, 0.0, &g).unwrap();
        assert_eq!(p.clear_within_m, Some(f64::from(1.2f32)));
        // The scanner 0.1 m ahead of the centre: the disc about the centre is 0.1 m smaller.
        let p = scan_points(&s, at, 0.1, &g).unwrap();
        assert!((p.clear_within_m.unwrap() - 1.1).abs() < 1e-6);
        // An invalid beam (NaN) says nothing of its direction: nothing is cleared.
        let p = scan_points(&scan(vec![1.9, f32::NAN, 1.5, 1.5]), at, 0.0, &g).unwrap();
        assert_eq!(p.clear_within_m, Some(0.0));
        // Every beam empty: free to range_max.
        let p = scan_points(&scan(vec![f32::INFINITY; 8]), at, 0.0, &g).unwrap();
        assert_eq!(p.clear_within_m, Some(3.5));
        // Segments: one per beam with a return beyond a cell or no return, a cell short.
        let p = scan_points(&s, at, 0.0, &g).unwrap();
        assert_eq!(p.free_segments.len(), 4);
        let (a, b) = p.free_segments[1];
        assert!(a.distance(Point2::new(2.0, 2.0)) < 1e-9);
        assert!(
            b.distance(Point2::new(2.0, 2.0 + 1.2 - 0.1)) < 1e-6,
            "{b:?}"
        );
        let (_, b) = p.free_segments[2];
        assert!(b.distance(Point2::new(2.0 - 3.4, 2.0)) < 1e-5, "{b:?}");
        // Half a turn: no disc.
        let mut half = scan(vec![1.9, 1.2, 1.5, 1.5]);
        half.angle_increment = std::f32::consts::PI / 4.0;
        let p = scan_points(&half, at, 0.0, &g).unwrap();
        assert_eq!(p.clear_within_m, None);
    }

    #[test]
    fn returns_are_placed_with_the_robot_heading() {
        let g = room();
        let s = scan(vec![1.0, 3.6, 0.01, 1.0]);
        // Facing +y: beam 0 points north, beam 3 (270°) east.
        let p = scan_points(
            &s,
            Pose2::new(2.0, 2.0, std::f64::consts::FRAC_PI_2),
            0.0,
            &g,
        )
        .unwrap();
        assert_eq!(p.skipped, 2, "beyond range_max and below range_min");
        assert!(p.new[0].distance(Point2::new(2.0, 3.0)) < 1e-6);
        assert!(p.new[1].distance(Point2::new(3.0, 2.0)) < 1e-6);
    }

    #[test]
    fn nan_scan_geometry_is_an_error() {
        let mut s = scan(vec![1.0]);
        s.angle_increment = f32::NAN;
        let e = scan_points(&s, Pose2::new(2.0, 2.0, 0.0), 0.0, &room()).unwrap_err();
        assert!(e.to_string().contains("angle_increment"));
    }

    #[test]
    fn cells_are_deduplicated() {
        let g = room();
        let cells = cells_of(
            &g,
            &[
                Point2::new(1.01, 1.01),
                Point2::new(1.05, 1.02),
                Point2::new(2.0, 2.0),
            ],
        );
        assert_eq!(cells, vec![Cell::new(10, 10), Cell::new(20, 20)]);
    }
}
