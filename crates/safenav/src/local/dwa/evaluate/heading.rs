//! The heading term's frames (eq 13): where each ω's heading is measured, kept beside the traces
//! so that the term is computed later for the scored samples only. A child of [`super`].

use super::pose_point;
use crate::geometry::Point2;
use crate::local::dwa::score::heading_score;

/// The heading pose of one ω: yaw (rad) and unit path `U_h` at the heading step, so that the
/// heading position of a sample is `start + v dt U_h`.
#[derive(Debug, Clone, Copy)]
pub(super) struct HeadingFrame {
    pub(super) yaw_rad: f64,
    pub(super) unit: Point2,
}

/// Every ω's [`HeadingFrame`] of the last evaluation, in the records' order (ω-major), so that
/// the heading term (eq 13) of any record can be computed after the traces, only for the
/// records a cycle scores: one `atan2` each, where computing it for every sample cost a tenth
/// of the cycle and a choice reads it only within the scored class.
#[derive(Debug, Clone, Default)]
pub(in crate::local::dwa) struct HeadingFrames {
    frames: Vec<HeadingFrame>,
    /// Samples per ω.
    per_omega: usize,
    start: Point2,
    dt_s: f64,
}

impl HeadingFrames {
    pub(super) fn clear(&mut self, per_omega: usize, start: Point2, dt_s: f64) {
        self.frames.clear();
        self.per_omega = per_omega;
        self.start = start;
        self.dt_s = dt_s;
    }

    pub(super) fn push(&mut self, frame: HeadingFrame) {
        self.frames.push(frame);
    }

    /// The raw heading term `H` of record `i` (speed `v_m_s`) toward `goal`: the same bits as
    /// when it was computed beside the trace.
    pub(in crate::local::dwa) fn heading(&self, i: usize, v_m_s: f64, goal: Point2) -> f64 {
        let f = self.frames[i / self.per_omega.max(1)];
        let at = pose_point(self.start, v_m_s * self.dt_s, f.unit);
        heading_score(at, f.yaw_rad, goal)
    }
}
