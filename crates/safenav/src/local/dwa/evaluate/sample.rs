//! One sample's trajectory constants, built for each sample (and with each margin) its passes
//! trace. A child of [`super`] for the cycle's constants.

use super::{CERTIFY_STEPS, EvalConfig, StepLen, pose_point};
use crate::geometry::Point2;
use crate::local::dwa::fmax;

/// The constants of one sample's trajectory.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    /// `v dt` (m, signed): pose k is `start + step_m U_k`.
    pub(super) step_m: f64,
    /// `|v| dt` (m): the arc length of one step.
    pub(super) len: f64,
    /// `len` for [`StepLen::within`].
    pub(super) steps: StepLen,
    /// Contact threshold on the centre path's clearance.
    pub(super) thr: f64,
    /// Exact values are computed up to this cap (a cached value equal to it means "at least"):
    /// enough to decide a step and to certify the next few, small enough to keep the search
    /// short.
    pub(super) cap: f64,
    /// The square of the clearance both ends of a step need for the step's segment to be clear
    /// of `thr` ([`super::contact::segment_certified`]): `thr² + len² / 4`, and 1e-9 m² (a few
    /// nm of clearance) for rounding. A square: a root per sample costs more than the test
    /// saves in an open field.
    pub(super) seg_thr2: f64,
}

impl Sample {
    pub(super) fn new(cfg: &EvalConfig, v: f64, w: f64) -> Self {
        Self::with_margin(cfg, v, w, 0.0)
    }

    /// The sample with `margin_m` added to its contact threshold.
    pub(super) fn with_margin(cfg: &EvalConfig, v: f64, w: f64, margin_m: f64) -> Self {
        let len = v.abs() * cfg.dt;
        let thr = cfg.threshold(v, w) + margin_m;
        Self {
            step_m: v * cfg.dt,
            len,
            steps: StepLen::new(len),
            thr,
            cap: thr + fmax(CERTIFY_STEPS * len, 1e-3),
            seg_thr2: thr * thr + 0.25 * len * len + 1e-9,
        }
    }

    /// The arc (m) driven by the start of step k: `k len`. (`k` goes through i64, one
    /// conversion instruction where usize's takes six; the same value below 2^63, and steps are
    /// far fewer.)
    #[inline]
    pub(super) fn arc_m(&self, k: usize) -> f64 {
        (k as i64) as f64 * self.len
    }

    /// Pose k's position.
    #[inline]
    pub(super) fn at(&self, cfg: &EvalConfig, unit: &[Point2], k: usize) -> Point2 {
        pose_point(cfg.start, self.step_m, unit[k])
    }
}
