//! What one sample's static trace leaves for the other samples of its ω: the clearance it
//! computed at each pose, a bound for theirs. A child of [`super`].

use super::Sample;

/// An exact static clearance computed at pose k of one sample of the current ω, which bounds
/// the clearance at pose k of every other sample of that ω: their positions `start + v dt U_k`
/// are `|Δv| dt |U_k| <= |Δv| dt k` apart (clearance is 1-Lipschitz). Neighbouring samples
/// (adjacent v) decide most of their contact tests from it, without an exact query of their
/// own: the v window of one cycle is narrow, so the bounds are tight.
#[derive(Debug, Clone, Copy)]
pub(super) struct Known {
    /// `min(exact clearance, cap)`, or -1 for none.
    pub(super) value: f64,
    /// `v dt` (m) of the sample it was computed for.
    pub(super) step_m: f64,
    /// `value` is below its cap, i.e. exact (else only a lower bound).
    pub(super) exact: bool,
}

impl Known {
    pub(super) const NONE: Self = Self {
        value: -1.0,
        step_m: 0.0,
        exact: false,
    };

    /// (lower, upper) bounds of the clearance at pose `k` of sample `s` from this value (`slack`:
    /// [`super::EvalConfig::known_slack`]); (0, ∞) for none.
    #[inline]
    pub(super) fn bounds(&self, s: &Sample, k: usize, slack: f64) -> (f64, f64) {
        if self.value < 0.0 {
            return (0.0, f64::INFINITY);
        }
        let d = (s.step_m - self.step_m).abs() * k as f64 * (1.0 + 1e-9) + slack;
        (
            self.value - d,
            if self.exact {
                self.value + d
            } else {
                f64::INFINITY
            },
        )
    }
}
