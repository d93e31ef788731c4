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
    /// Where it was at the last observation, and when (s).
    last_position: Point2,
    last_t_s: f64,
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

    /// Records this cycle's observations, made at time `t_s` (s, any monotonic clock): a
    /// velocity opposite to the last one seen marks a turn, placed where the obstacle turned
    /// between the two observations (on its line of motion, exact for a constant speed and an
    /// instant turn), not where it is now: it was seen only after it had come back part of the
    /// way, and a sweep taken to end there is short by up to a period's travel, about the
    /// margin a robot resting beside it keeps.
    pub fn observe(&mut self, sensed: &[TrackedObstacle], t_s: f64) {
        for o in sensed {
            let u = o.velocity_m_s;
            match self.tracks.iter_mut().find(|t| t.id == o.id) {
                Some(t) => {
                    let w = t.last_velocity_m_s;
                    if u.x * w.x + u.y * w.y < 0.0 {
                        let turn = turn_point(t.last_position, w, o.position, u, t_s - t.last_t_s);
                        t.turns = [Some(turn), t.turns[0]];
                    }
                    if u.x != 0.0 || u.y != 0.0 {
                        t.last_velocity_m_s = u;
                    }
                    t.last_position = o.position;
                    t.last_t_s = t_s;
                }
                None => self.tracks.push(Track {
                    id: o.id,
                    last_velocity_m_s: u,
                    last_position: o.position,
                    last_t_s: t_s,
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
            let Some(behind_m) = second else {
                out.push(first);
                continue;
            };
            // Both ends: every later leg of the patrol within the reach, each the obstacle's
            // motion reflected about the ends so far. Along `dir` from the centre now, with
            // `A = ahead`, `L = ahead + behind`, leg `j >= 1` starts at the turn at
            // `(A + (j - 1) L) / |u|` and is the motion of an image that started at `2A + 2mL`
            // with `-u` (odd `j = 2m + 1`) or at `-2mL` with `u` (even `j = 2m`). A patrol
            // shorter than the reach turns many times in it: two images (the first two turns)
            // left the robot resting in the sweep once the second had passed, where the real
            // obstacle came back (issue 10's hit_at_rest).
            let len_m = ahead_m + behind_m;
            let turn_at = |j: usize| (ahead_m + (j - 1) as f64 * len_m) / speed;
            let last = (3..=MAX_LEGS)
                .take_while(|&j| turn_at(j) < horizon_s)
                .last()
                .unwrap_or(2);
            first.vanishes_at_s = turn_at(2);
            out.push(first);
            for j in 2..=last {
                let m = (j / 2) as f64;
                let (start_m, sign) = if j % 2 == 1 {
                    (2.0 * ahead_m + 2.0 * m * len_m, -1.0)
                } else {
                    (-2.0 * m * len_m, 1.0)
                };
                out.push(DynamicObstacle {
                    shape: o.shape,
                    position: Point2::new(
                        o.position.x + start_m * dir.x,
                        o.position.y + start_m * dir.y,
                    ),
                    velocity_m_s: Point2::new(sign * u.x, sign * u.y),
                    appears_at_s: turn_at(j),
                    vanishes_at_s: if j < last {
                        turn_at(j + 1)
                    } else {
                        f64::INFINITY
                    },
                    hypothetical: false,
                });
            }
        }
    }
}

/// Most legs of one patrol predicted ([`PatrolTracker::mirrors`]): each is one more obstacle
/// for every trajectory of the cycle to be traced against.
const MAX_LEGS: usize = 8;

/// Where an obstacle seen at `p0` moving with `u0` and, `dt_s` later, at `p1` moving with the
/// reversed `u1` turned: on the line of its motion before the turn, at arc length
/// `s = (s1 + |u| dt) / 2` from `p0` (`s1`: `p1`'s offset along that line; `|u|` the faster of
/// the two speeds), which is exact for a constant speed and an instant turn, and never short of
/// the farther of the two observations nor beyond `|u| dt`. Without a usable `dt_s`: the
/// farther of the two.
fn turn_point(p0: Point2, u0: Point2, p1: Point2, u1: Point2, dt_s: f64) -> Point2 {
    let speed0 = u0.x.hypot(u0.y);
    if !(speed0 > 0.0 && speed0.is_finite()) {
        return p1;
    }
    let d = Point2::new(u0.x / speed0, u0.y / speed0);
    let s1 = (p1.x - p0.x) * d.x + (p1.y - p0.y) * d.y;
    let seen = s1.max(0.0);
    let reach = speed0.max(u1.x.hypot(u1.y)) * dt_s;
    let s = if reach.is_finite() && reach > seen {
        (0.5 * (s1 + reach)).clamp(seen, reach)
    } else {
        seen
    };
    if !s.is_finite() {
        return p1;
    }
    Point2::new(p0.x + s * d.x, p0.y + s * d.y)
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
        tracker.observe(&[sensed(Point2::new(1.2, 0.5), Point2::new(0.2, 0.0))], 0.0);
        // It turned at 1.3 m and now moves back.
        tracker.observe(
            &[sensed(Point2::new(1.3, 0.5), Point2::new(-0.2, 0.0))],
            0.5,
        );
        tracker.observe(
            &[sensed(Point2::new(0.8, 0.5), Point2::new(-0.2, 0.0))],
            3.0,
        );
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
        tracker.observe(
            &[sensed(Point2::new(0.9, 0.5), Point2::new(0.2, 0.0))],
            10.5,
        );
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
        tracker.observe(&[o], 0.0);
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
        seen.observe(&[sensed(Point2::new(1.7, 0.5), Point2::new(0.2, 0.0))], 0.0);
        seen.observe(
            &[sensed(Point2::new(1.8, 0.5), Point2::new(-0.2, 0.0))],
            0.5,
        );
        seen.observe(&[sensed(Point2::new(1.5, 0.5), Point2::new(0.2, 0.0))], 2.0);
        let mut out2 = Vec::new();
        seen.mirrors(&[o], &g, 3.0, &mut out2);
        assert!(out2.iter().all(|d| !d.hypothetical), "{out2:?}");
    }

    #[test]
    fn a_turn_is_placed_where_it_happened_between_two_observations() {
        let mut tracker = PatrolTracker::new();
        // Moving +x at 0.2 m/s, at 1.2 m at t = 0; it turns at 1.3 m at t = 0.5 and is seen
        // coming back at t = 0.6, at 1.28 m: the turn is at 1.3 m, not at 1.28 m.
        tracker.observe(&[sensed(Point2::new(1.2, 0.5), Point2::new(0.2, 0.0))], 0.0);
        tracker.observe(
            &[sensed(Point2::new(1.28, 0.5), Point2::new(-0.2, 0.0))],
            0.6,
        );
        let ends = tracker.tracks[0].turns;
        assert!((ends[0].unwrap().x - 1.3).abs() < 1e-12, "{ends:?}");
        // Without a usable interval: the farther of the two observations.
        assert_eq!(
            turn_point(
                Point2::new(1.2, 0.5),
                Point2::new(0.2, 0.0),
                Point2::new(1.28, 0.5),
                Point2::new(-0.2, 0.0),
                f64::NAN
            ),
            Point2::new(1.28, 0.5)
        );
        // Never beyond a period's travel from the first observation.
        let p = turn_point(
            Point2::new(1.2, 0.5),
            Point2::new(0.2, 0.0),
            Point2::new(1.0, 0.5),
            Point2::new(-0.2, 0.0),
            0.5,
        );
        assert!(p.x <= 1.3 + 1e-12 && p.x >= 1.2, "{p:?}");
    }

    #[test]
    fn a_patrol_shorter_than_the_reach_is_predicted_through_all_its_turns() {
        // Between observed turns at 1.0 m and 1.4 m, at 0.2 m/s: a turn every 2 s.
        let g = corridor_with_wall_at_x(19);
        let mut tracker = PatrolTracker::new();
        tracker.observe(&[sensed(Point2::new(1.3, 0.5), Point2::new(0.2, 0.0))], 0.0);
        tracker.observe(
            &[sensed(Point2::new(1.4, 0.5), Point2::new(-0.2, 0.0))],
            0.5,
        );
        tracker.observe(
            &[sensed(Point2::new(1.1, 0.5), Point2::new(-0.2, 0.0))],
            2.0,
        );
        tracker.observe(&[sensed(Point2::new(1.0, 0.5), Point2::new(0.2, 0.0))], 2.5);
        let o = sensed(Point2::new(1.2, 0.5), Point2::new(0.2, 0.0));
        let mut out = vec![DynamicObstacle::new(o.shape, o.position, o.velocity_m_s)];
        tracker.mirrors(&[o], &g, 9.0, &mut out);
        // The real motion: up to 1.4 m by 1 s, down to 1.0 m by 3 s, up by 5 s, down by 7 s...
        let real = |t: f64| {
            let s = (0.2 + 0.2 * t).rem_euclid(0.8); // distance from 1.0 m along the cycle
            1.0 + if s <= 0.4 { s } else { 0.8 - s }
        };
        for i in 0..90 {
            let t = 0.1 * i as f64 + 0.05;
            let here: Vec<f64> = out
                .iter()
                .filter(|d| !d.hypothetical && d.exists_at(t))
                .map(|d| d.position_at(t).x)
                .collect();
            assert_eq!(here.len(), 1, "t {t}: {here:?} of {out:?}");
            assert!(
                (here[0] - real(t)).abs() < 1e-9,
                "t {t}: {} vs {}",
                here[0],
                real(t)
            );
        }
    }
}
