//! Predicting moving obstacles that turn back: the paper's obstacles patrol a segment back and
//! forth, and a constant-velocity prediction misses the turn, so a robot waiting beside the end
//! of a sweep is hit by an obstacle it predicted to be leaving.
//!
//! The tracker watches each obstacle (by its track identity) and records where its velocity
//! reversed. For the local planner it adds *mirror images*: an obstacle at `c` moving with `u`
//! that will turn at the end `E` ahead of it is, after the turn, exactly where a mirror
//! obstacle at `2E - c` moving with `-u` is (reflection about `E`); the mirror of that mirror
//! about the end behind covers the second turn. A mirror appears at the time of its turn
//! ([`DynamicObstacle::appears_at_s`]); before that it would stand beyond the end, where the real
//! obstacle never is but the robot may well be.
//!
//! The end ahead is the nearest turning point observed ahead along the line of motion, or, when
//! none was seen, the first place along that line where the obstacle's shape would overlap a
//! known obstacle (it cannot pass through walls). Nothing is added when no end lies within the
//! obstacle's reach over the horizon. Cost: O(obstacles × reach / resolution) per cycle, no
//! allocation after warm-up.

use crate::geometry::Point2;
use crate::grid::{Cell, OccupancyGrid};
use crate::local::obstacles::DynamicObstacle;
use crate::local::tracked::TrackedObstacle;
use crate::shape::ObstacleShape;

/// What is remembered of one obstacle.
#[derive(Debug, Clone, Copy)]
struct Track {
    id: usize,
    last_velocity_m_s: Point2,
    /// The last two places where its velocity reversed.
    turns: [Option<Point2>; 2],
}

/// Remembers where moving obstacles turned back and predicts their next turns.
#[derive(Debug, Clone, Default)]
pub struct PatrolTracker {
    tracks: Vec<Track>,
}

impl PatrolTracker {
    /// An empty tracker.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records this cycle's observations: a velocity opposite to the last one seen marks a turn
    /// at the current position.
    pub fn observe(&mut self, sensed: &[TrackedObstacle]) {
        for o in sensed {
            let u = o.velocity_m_s;
            match self.tracks.iter_mut().find(|t| t.id == o.id) {
                Some(t) => {
                    let w = t.last_velocity_m_s;
                    if u.x * w.x + u.y * w.y < 0.0 {
                        t.turns = [Some(o.position), t.turns[0]];
                    }
                    if u.x != 0.0 || u.y != 0.0 {
                        t.last_velocity_m_s = u;
                    }
                }
                None => self.tracks.push(Track {
                    id: o.id,
                    last_velocity_m_s: u,
                    turns: [None, None],
                }),
            }
        }
    }

    /// The sweeps of the obstacles in `sensed` whose two ends were both seen: `(end, end, shape)`
    /// for each, the segment its centre patrols.
    pub fn sweeps(&self, sensed: &[TrackedObstacle]) -> Vec<(Point2, Point2, ObstacleShape)> {
        sensed
            .iter()
            .filter_map(|o| {
                let t = self.tracks.iter().find(|t| t.id == o.id)?;
                match t.turns {
                    [Some(a), Some(b)] if a.distance(b) > 0.0 => Some((a, b, o.shape)),
                    _ => None,
                }
            })
            .collect()
    }

    /// Appends to `out` the mirror images of every sensed obstacle that can turn back within
    /// `horizon_s` (see the module docs), using `known` for the walls. A sensed obstacle that
    /// `out` already holds (same position and velocity, there now) is given its turn time as
    /// [`DynamicObstacle::vanishes_at_s`]: from then on its mirror stands for it, and each mirror
    /// likewise vanishes at the next turn.
    pub fn mirrors(
        &self,
        sensed: &[TrackedObstacle],
        known: &OccupancyGrid,
        horizon_s: f64,
        out: &mut Vec<DynamicObstacle>,
    ) {
        for o in sensed {
            let u = o.velocity_m_s;
            let speed = u.x.hypot(u.y);
            if !(speed > 0.0 && speed.is_finite() && horizon_s > 0.0) {
                continue;
            }
            let dir = Point2::new(u.x / speed, u.y / speed);
            let reach_m = speed * horizon_s;
            let turns = self
                .tracks
                .iter()
                .find(|t| t.id == o.id)
                .map_or([None, None], |t| t.turns);
            let seen_ahead = turns
                .iter()
                .flatten()
                .any(|t| (t.x - o.position.x) * dir.x + (t.y - o.position.y) * dir.y > 0.0);
            if !seen_ahead {
                // Where it turns is unknown: it may turn right now.
                out.push(DynamicObstacle {
                    shape: o.shape,
                    position: o.position,
                    velocity_m_s: Point2::new(-u.x, -u.y),
                    appears_at_s: 0.0,
                    vanishes_at_s: f64::INFINITY,
                    hypothetical: true,
                });
            }
            let Some(ahead_m) = end_along(o, dir, reach_m, &turns, known) else {
                continue;
            };
            // The obstacle itself, if the caller listed it, is gone once it turns.
            let turn_s = ahead_m / speed;
            if let Some(me) = out.iter_mut().find(|d| {
                d.position == o.position
                    && d.velocity_m_s == u
                    && d.appears_at_s == 0.0
                    && d.vanishes_at_s > turn_s
            }) {
                me.vanishes_at_s = turn_s;
            }
            // After turning at `c + ahead dir`: the mirror about that end.
            let mut first = DynamicObstacle {
                shape: o.shape,
                position: Point2::new(
                    o.position.x + 2.0 * ahead_m * dir.x,
                    o.position.y + 2.0 * ahead_m * dir.y,
                ),
                velocity_m_s: Point2::new(-u.x, -u.y),
                appears_at_s: turn_s,
                vanishes_at_s: f64::INFINITY,
                hypothetical: false,
            };
            // After the second turn, at the end behind the obstacle.
            let back = Point2::new(-dir.x, -dir.y);
            let left_m = reach_m - 2.0 * ahead_m;
            let second = if left_m > 0.0 {
                end_along(o, back, left_m, &turns, known)
            } else {
                None
            };
            if let Some(behind_m) = second {
                first.vanishes_at_s = (2.0 * ahead_m + behind_m) / speed;
            }
            out.push(first);
            if let Some(behind_m) = second {
                // The first mirror reflected about `c - behind dir`.
                out.push(DynamicObstacle {
                    shape: o.shape,
                    position: Point2::new(
                        o.position.x - 2.0 * (ahead_m + behind_m) * dir.x,
                        o.position.y - 2.0 * (ahead_m + behind_m) * dir.y,
                    ),
                    velocity_m_s: u,
                    appears_at_s: (2.0 * ahead_m + behind_m) / speed,
                    vanishes_at_s: f64::INFINITY,
                    hypothetical: false,
                });
            }
        }
    }
}

/// Distance (m) from the obstacle's centre to where it turns along `dir`, if within `reach_m`:
/// the nearest observed turn ahead, else the first wall contact of its shape.
fn end_along(
    o: &TrackedObstacle,
    dir: Point2,
    reach_m: f64,
    turns: &[Option<Point2>; 2],
    known: &OccupancyGrid,
) -> Option<f64> {
    let observed = turns
        .iter()
        .flatten()
        .map(|t| (t.x - o.position.x) * dir.x + (t.y - o.position.y) * dir.y)
        .filter(|&s| s > 0.0)
        .fold(f64::INFINITY, f64::min);
    if observed <= reach_m {
        return Some(observed);
    }
    let step = 0.25 * known.resolution_m();
    let mut s = step;
    while s <= reach_m + step {
        let c = Point2::new(o.position.x + s * dir.x, o.position.y + s * dir.y);
        if !shape_fits(known, o.shape, c) {
            return Some((s - step).max(0.0));
        }
        s += step;
    }
    None
}

/// True when the shape centred at `c` overlaps only free cells of `known` (a disc is tested by
/// its bounding square, which turns it back early: the safe side).
fn shape_fits(known: &OccupancyGrid, shape: ObstacleShape, c: Point2) -> bool {
    let h = match shape {
        ObstacleShape::Square { half_side_m } => half_side_m,
        ObstacleShape::Disc { radius_m } => radius_m,
    };
    // Shrunk a little so that a shape exactly filling a free cell does not touch its neighbours.
    let e = 1e-9 * known.resolution_m();
    let (Some(lo), Some(hi)) = (
        known.cell_from_world(Point2::new(c.x - h + e, c.y - h + e)),
        known.cell_from_world(Point2::new(c.x + h - e, c.y + h - e)),
    ) else {
        return false;
    };
    (lo.y..=hi.y).all(|y| (lo.x..=hi.x).all(|x| !known.is_blocked(Cell::new(x, y))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn sensed(position: Point2, velocity: Point2) -> TrackedObstacle {
        TrackedObstacle {
            id: 0,
            shape: ObstacleShape::cell_square(0.2),
            position,
            velocity_m_s: velocity,
        }
    }

    fn corridor_with_wall_at_x(x_cell: usize) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(20, 5, 0.2, Point2::new(0.0, 0.0)).unwrap();
        for y in 0..5 {
            g.set(Cell::new(x_cell, y), CellState::Occupied).unwrap();
        }
        g
    }

    #[test]
    fn a_wall_ahead_gives_the_mirror_about_the_wall_contact() {
        let g = corridor_with_wall_at_x(10); // wall from x = 2.0 m
        let o = sensed(Point2::new(1.5, 0.5), Point2::new(0.2, 0.0));
        let mut out = Vec::new();
        PatrolTracker::new().mirrors(&[o], &g, 3.0, &mut out);
        // The wall's end was never seen turning it back: it may also turn right now.
        assert!(out.iter().any(|d| d.hypothetical
            && d.position == o.position
            && d.velocity_m_s == Point2::new(-0.2, 0.0)));
        let m = *out.iter().find(|d| !d.hypothetical).unwrap();
        // The square touches the wall when its centre is at 1.9 m (within a quarter cell).
        let end = 0.5 * (o.position.x + m.position.x);
        assert!((1.85..=1.9 + 1e-9).contains(&end), "end {end}");
        assert_eq!(m.velocity_m_s, Point2::new(-0.2, 0.0));
        // After the turn the mirror is where the real obstacle is.
        let t = 2.0;
        let real_x = end - (o.position.x + 0.2 * t - end);
        assert!((m.position_at(t).x - real_x).abs() < 1e-9);
    }

    #[test]
    fn nothing_when_no_end_is_within_reach() {
        let g = corridor_with_wall_at_x(19);
        let o = sensed(Point2::new(0.5, 0.5), Point2::new(0.1, 0.0));
        let mut out = Vec::new();
        PatrolTracker::new().mirrors(&[o], &g, 3.0, &mut out);
        // Only the possibility that it turns back at any moment.
        assert!(out.len() == 1 && out[0].hypothetical, "{out:?}");
        // A standing obstacle has nothing to mirror.
        out.clear();
        PatrolTracker::new().mirrors(&[sensed(o.position, Point2::default())], &g, 3.0, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn an_observed_turn_is_the_end_ahead() {
        let g = corridor_with_wall_at_x(19);
        let mut tracker = PatrolTracker::new();
        tracker.observe(&[sensed(Point2::new(1.2, 0.5), Point2::new(0.2, 0.0))]);
        // It turned at 1.3 m and now moves back.
        tracker.observe(&[sensed(Point2::new(1.3, 0.5), Point2::new(-0.2, 0.0))]);
        tracker.observe(&[sensed(Point2::new(0.8, 0.5), Point2::new(-0.2, 0.0))]);
        // Back at 0.8 m moving away from the turn: its end ahead is the map's edge (0 m, the
        // square touches it at 0.1 m), and after that it comes back toward 1.3 m.
        let mut out = Vec::new();
        tracker.mirrors(
            &[sensed(Point2::new(0.8, 0.5), Point2::new(-0.2, 0.0))],
            &g,
            10.0,
            &mut out,
        );
        out.retain(|d| !d.hypothetical);
        assert_eq!(out.len(), 2, "{out:?}");
        assert!((out[0].position.x - (0.8 - 1.4)).abs() < 1e-9, "{out:?}");
        // Second turn at 1.3 m: the real obstacle is back at 0.1 m at t = 3.5 s, at 1.3 m at
        // t = 9.5 s, and at 1.1 m at t = 10.5 s: so is the second mirror.
        assert!((out[1].position_at(10.5).x - 1.1).abs() < 1e-9, "{out:?}");
        // Later, moving toward the observed turn.
        let mut out = Vec::new();
        tracker.observe(&[sensed(Point2::new(0.9, 0.5), Point2::new(0.2, 0.0))]);
        tracker.mirrors(
            &[sensed(Point2::new(0.9, 0.5), Point2::new(0.2, 0.0))],
            &g,
            3.0,
            &mut out,
        );
        assert!(
            (0.5 * (0.9 + out[0].position.x) - 1.3).abs() < 1e-9,
            "{out:?}"
        );
    }

    #[test]
    fn a_listed_obstacle_vanishes_at_its_turn_and_its_mirror_takes_over() {
        let g = corridor_with_wall_at_x(10);
        let o = sensed(Point2::new(1.5, 0.5), Point2::new(0.2, 0.0));
        let mut out = vec![DynamicObstacle::new(o.shape, o.position, o.velocity_m_s)];
        let mut tracker = PatrolTracker::new();
        tracker.observe(&[o]);
        tracker.mirrors(&[o], &g, 10.0, &mut out);
        let turn = out[0].vanishes_at_s;
        assert!(turn.is_finite() && turn > 0.0, "{out:?}");
        let mirror = out
            .iter()
            .find(|d| !d.hypothetical && d.appears_at_s > 0.0)
            .unwrap();
        assert_eq!(mirror.appears_at_s, turn);
        // Before the turn only the obstacle exists, after it only the mirror.
        assert!(out[0].exists_at(turn - 1e-9) && !out[0].exists_at(turn));
        assert!(!mirror.exists_at(turn - 1e-9) && mirror.exists_at(turn));
        // An observed turn ahead means it is known where it turns: no hypothetical image.
        let mut seen = PatrolTracker::new();
        seen.observe(&[sensed(Point2::new(1.7, 0.5), Point2::new(0.2, 0.0))]);
        seen.observe(&[sensed(Point2::new(1.8, 0.5), Point2::new(-0.2, 0.0))]);
        seen.observe(&[sensed(Point2::new(1.5, 0.5), Point2::new(0.2, 0.0))]);
        let mut out2 = Vec::new();
        seen.mirrors(&[o], &g, 3.0, &mut out2);
        assert!(out2.iter().all(|d| !d.hypothetical), "{out2:?}");
    }
}
