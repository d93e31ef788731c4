//! Scan returns the map lacks -> clusters -> tracks: moving obstacles with a velocity, or new
//! static obstacles to learn into the map.
//!
//! A deliberately simple tracker (no Kalman filter, no data-association optimisation):
//! - **Clusters**: returns closer than `cluster_gap_m` to some return of a cluster join it
//!   (single linkage). A cluster's position is its centroid; its size the largest distance of a
//!   return from the centroid plus half a grid cell (a beam sees only the near side of an object).
//! - **Association**: each cluster goes to the nearest live track whose predicted position
//!   (last position + velocity x elapsed time) is within `gate_m`, nearest pairs first; the
//!   others start new tracks. A track unseen for `forget_after_s` is dropped.
//! - **Velocity**: displacement between the oldest and the newest position of the track's
//!   history (`history` frames) over their time difference: a finite difference over several
//!   frames, which averages the centroid's jitter as the visible side of an object changes.
//! - **Class**: a track with `min_frames` or more positions is *moving* once its speed exceeds
//!   `moving_speed_m_s` (and stays moving: a walker who pauses is still a walker); it is
//!   *static* only after `static_frames` such frames in a row below that speed (a walker seen
//!   first where it turns round is still for a frame or two, never for eight). Tracks not yet
//!   classified are reported as obstacles with zero velocity, so the robot avoids them without
//!   writing them into its map; static tracks' returns become map cells (for good).

use std::collections::VecDeque;

use safenav::Point2;

/// Tracker settings (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackerParams {
    /// Largest gap between two returns of one cluster (m). Default 0.2.
    pub cluster_gap_m: f64,
    /// Largest distance from a track's prediction to a cluster it takes (m). Default 0.5.
    pub gate_m: f64,
    /// Positions kept per track. Default 5.
    pub history: usize,
    /// Positions needed before a track is classified. Default 3.
    pub min_frames: usize,
    /// Speed above which a track is moving (m/s). Default 0.1.
    pub moving_speed_m_s: f64,
    /// Consecutive classified frames below `moving_speed_m_s` before a track is static.
    /// Default 8 (0.8 s at 10 Hz).
    pub static_frames: usize,
    /// A track not seen for this long is dropped (s). Default 0.6.
    pub forget_after_s: f64,
    /// Smallest reported obstacle radius (m). Default 0.1.
    pub min_radius_m: f64,
}

impl Default for TrackerParams {
    fn default() -> Self {
        Self {
            cluster_gap_m: 0.2,
            gate_m: 0.5,
            history: 5,
            min_frames: 3,
            moving_speed_m_s: 0.1,
            static_frames: 8,
            forget_after_s: 0.6,
            min_radius_m: 0.1,
        }
    }
}

/// A cluster of returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Centroid (map frame, m).
    pub centre: Point2,
    /// Largest distance of a return from the centroid (m).
    pub spread_m: f64,
    /// The returns.
    pub points: Vec<Point2>,
}

/// What a track is believed to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackClass {
    /// Too few frames to tell.
    Young,
    /// Not moving: its returns are learned as map cells.
    Static,
    /// Moving: reported with its velocity.
    Moving,
}

/// An obstacle the navigator should avoid without learning it into the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedObstacle {
    /// Track identity (stable across frames).
    pub id: usize,
    /// Centre (map frame, m).
    pub position: Point2,
    /// Velocity (m/s, map frame); zero for young tracks.
    pub velocity_m_s: Point2,
    /// Disc radius (m).
    pub radius_m: f64,
    /// Moving or young.
    pub class: TrackClass,
}

#[derive(Debug, Clone)]
struct Track {
    id: usize,
    history: VecDeque<(f64, Point2)>,
    radius_m: f64,
    class: TrackClass,
    still_frames: usize,
}

impl Track {
    fn last(&self) -> (f64, Point2) {
        self.history
            .back()
            .copied()
            .unwrap_or((0.0, Point2::new(0.0, 0.0)))
    }

    fn velocity(&self) -> Point2 {
        match (self.history.front(), self.history.back()) {
            (Some(&(t0, p0)), Some(&(t1, p1))) if t1 - t0 > 1e-6 => {
                Point2::new((p1.x - p0.x) / (t1 - t0), (p1.y - p0.y) / (t1 - t0))
            }
            _ => Point2::new(0.0, 0.0),
        }
    }

    fn predicted(&self, t_s: f64) -> Point2 {
        let (t, p) = self.last();
        let v = self.velocity();
        Point2::new(p.x + v.x * (t_s - t), p.y + v.y * (t_s - t))
    }
}

/// One frame's result.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrackerOutput {
    /// Moving and young tracks seen in this frame.
    pub obstacles: Vec<TrackedObstacle>,
    /// Returns of static tracks: to be learned as map cells.
    pub static_points: Vec<Point2>,
}

/// The tracker's state.
#[derive(Debug, Clone)]
pub struct Tracker {
    params: TrackerParams,
    tracks: Vec<Track>,
    next_id: usize,
}

/// Returns beyond this count per scan are ignored for clustering (single linkage is O(n²)); a
/// real 360-beam scan has at most a few hundred new returns.
const MAX_NEW_RETURNS: usize = 2000;

/// Single-linkage clusters of `points` (see the module doc).
pub fn cluster(points: &[Point2], gap_m: f64) -> Vec<Cluster> {
    let points = &points[..points.len().min(MAX_NEW_RETURNS)];
    let mut label = vec![usize::MAX; points.len()];
    let mut clusters: Vec<Vec<Point2>> = Vec::new();
    for seed in 0..points.len() {
        if label[seed] != usize::MAX {
            continue;
        }
        let id = clusters.len();
        label[seed] = id;
        let mut members = vec![seed];
        let mut k = 0;
        while k < members.len() {
            let p = points[members[k]];
            for (j, q) in points.iter().enumerate() {
                if label[j] == usize::MAX && p.distance(*q) <= gap_m {
                    label[j] = id;
                    members.push(j);
                }
            }
            k += 1;
        }
        clusters.push(members.into_iter().map(|i| points[i]).collect());
    }
    clusters
        .into_iter()
        .map(|pts| {
            let n = pts.len() as f64;
            let centre = Point2::new(
                pts.iter().map(|p| p.x).sum::<f64>() / n,
                pts.iter().map(|p| p.y).sum::<f64>() / n,
            );
            let spread_m = pts.iter().map(|p| p.distance(centre)).fold(0.0, f64::max);
            Cluster {
                centre,
                spread_m,
                points: pts,
            }
        })
        .collect()
}

impl Tracker {
    /// An empty tracker.
    pub fn new(params: TrackerParams) -> Self {
        Self {
            params,
            tracks: Vec::new(),
            next_id: 0,
        }
    }

    /// Live tracks.
    pub fn track_count(&self) -> usize {
        self.tracks.len()
    }

    /// Forgets every track (a new map, a new goal).
    pub fn clear(&mut self) {
        self.tracks.clear();
    }

    /// Feeds the returns the map lacks of one scan taken at `t_s` (s, any monotonic clock);
    /// `half_cell_m` is added to each cluster's radius.
    pub fn update(&mut self, t_s: f64, new_points: &[Point2], half_cell_m: f64) -> TrackerOutput {
        let p = self.params;
        self.tracks
            .retain(|tr| t_s - tr.last().0 <= p.forget_after_s);
        let clusters = cluster(new_points, p.cluster_gap_m);
        // Nearest pairs first, each track and cluster used once.
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (ci, c) in clusters.iter().enumerate() {
            for (ti, tr) in self.tracks.iter().enumerate() {
                let d = tr.predicted(t_s).distance(c.centre);
                if d <= p.gate_m {
                    pairs.push((d, ci, ti));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut cluster_track = vec![None; clusters.len()];
        let mut track_used = vec![false; self.tracks.len()];
        for (_, ci, ti) in pairs {
            if cluster_track[ci].is_none() && !track_used[ti] {
                cluster_track[ci] = Some(ti);
                track_used[ti] = true;
            }
        }
        let mut out = TrackerOutput::default();
        for (ci, c) in clusters.into_iter().enumerate() {
            let radius_m = (c.spread_m + half_cell_m).max(p.min_radius_m);
            let ti = match cluster_track[ci] {
                Some(ti) => ti,
                None => {
                    self.tracks.push(Track {
                        id: self.next_id,
                        history: VecDeque::new(),
                        radius_m,
                        class: TrackClass::Young,
                        still_frames: 0,
                    });
                    self.next_id += 1;
                    self.tracks.len() - 1
                }
            };
            let tr = &mut self.tracks[ti];
            tr.history.push_back((t_s, c.centre));
            while tr.history.len() > p.history.max(2) {
                tr.history.pop_front();
            }
            // The largest extent seen: a walker seen from the side is wider than from the front.
            tr.radius_m = tr.radius_m.max(radius_m);
            if tr.history.len() >= p.min_frames && tr.class != TrackClass::Moving {
                let v = tr.velocity();
                if v.x.hypot(v.y) > p.moving_speed_m_s {
                    tr.class = TrackClass::Moving;
                } else {
                    tr.still_frames += 1;
                    if tr.still_frames >= p.static_frames.max(1) {
                        tr.class = TrackClass::Static;
                    }
                }
            }
            match tr.class {
                TrackClass::Static => out.static_points.extend_from_slice(&c.points),
                class => out.obstacles.push(TrackedObstacle {
                    id: tr.id,
                    position: c.centre,
                    velocity_m_s: if class == TrackClass::Moving {
                        tr.velocity()
                    } else {
                        Point2::new(0.0, 0.0)
                    },
                    radius_m: tr.radius_m,
                    class,
                }),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The near half of a disc of radius 0.15 at `c`, seen from the origin.
    fn arc(c: Point2) -> Vec<Point2> {
        let toward = (-c.y).atan2(-c.x);
        (-4..=4)
            .map(|k| {
                let a = toward + k as f64 * 0.35;
                Point2::new(c.x + 0.15 * a.cos(), c.y + 0.15 * a.sin())
            })
            .collect()
    }

    #[test]
    fn clusters_split_at_gaps() {
        let mut pts = arc(Point2::new(2.0, 0.0));
        pts.extend(arc(Point2::new(0.0, 2.0)));
        let c = cluster(&pts, 0.2);
        assert_eq!(c.len(), 2);
        // The centroid of a half circle sits 0.09 m inside it: the ends are ~0.16 m from it.
        assert!(
            c.iter().all(|c| c.points.len() == 9 && c.spread_m < 0.2),
            "{c:?}"
        );
    }

    #[test]
    fn a_walker_is_tracked_as_moving_with_its_velocity() {
        let mut t = Tracker::new(TrackerParams::default());
        let mut out = TrackerOutput::default();
        for k in 0..8 {
            let ts = 0.1 * k as f64;
            out = t.update(ts, &arc(Point2::new(2.0 + 0.4 * ts, 1.0 - 0.3 * ts)), 0.025);
            if k < 2 {
                assert_eq!(out.obstacles[0].class, TrackClass::Young);
                assert_eq!(out.obstacles[0].velocity_m_s, Point2::new(0.0, 0.0));
            }
        }
        assert!(out.static_points.is_empty());
        assert_eq!(out.obstacles.len(), 1);
        let o = out.obstacles[0];
        assert_eq!((o.id, o.class), (0, TrackClass::Moving));
        assert!(
            (o.velocity_m_s.x - 0.4).abs() < 0.02 && (o.velocity_m_s.y + 0.3).abs() < 0.02,
            "{o:?}"
        );
        assert!(o.radius_m >= 0.15, "{o:?}");
    }

    #[test]
    fn a_box_that_stays_put_becomes_static_points() {
        let mut t = Tracker::new(TrackerParams::default());
        let pts = arc(Point2::new(1.0, 1.0));
        let outs: Vec<_> = (0..12)
            .map(|k| t.update(0.1 * k as f64, &pts, 0.025))
            .collect();
        // Classified from frame min_frames - 1 = 2 on, static after 8 still frames: frame 9.
        let first = outs.iter().position(|o| !o.static_points.is_empty());
        assert_eq!(first, Some(9));
        assert_eq!(outs[9].static_points.len(), pts.len());
        assert!(outs[8].obstacles.len() == 1 && outs[10].obstacles.is_empty());
    }

    #[test]
    fn a_walker_first_seen_where_it_turns_round_is_never_static() {
        let mut t = Tracker::new(TrackerParams::default());
        for k in 0..30 {
            let ts = 0.1 * k as f64;
            // 0.25 m/s back and forth, turning round at t = 0.2 s and every 2 s after.
            let phase = (ts + 0.8) % 2.0;
            let x = 2.0 + 0.25 * if phase < 1.0 { phase } else { 2.0 - phase };
            let out = t.update(ts, &arc(Point2::new(x, 1.0)), 0.025);
            assert!(out.static_points.is_empty(), "frame {k}: learned as static");
        }
    }

    #[test]
    fn unseen_tracks_are_forgotten_and_two_objects_keep_their_ids() {
        let mut t = Tracker::new(TrackerParams::default());
        for k in 0..3 {
            let ts = 0.1 * k as f64;
            let mut pts = arc(Point2::new(2.0 + 0.5 * ts, 0.0));
            pts.extend(arc(Point2::new(0.0, 2.0 - 0.5 * ts)));
            let out = t.update(ts, &pts, 0.025);
            let mut ids: Vec<_> = out.obstacles.iter().map(|o| o.id).collect();
            ids.sort();
            assert_eq!(ids, vec![0, 1]);
        }
        t.update(2.0, &[], 0.025);
        assert_eq!(t.track_count(), 0);
    }
}
