//! Numbers in messages: Rust prints an `f64` in full decimal (`1e300` becomes 301 digits), which
//! buries the message; [`num`] switches to scientific notation for very large and very small
//! magnitudes and prints every other number exactly as `{}` does.

use std::fmt;

/// Magnitudes at or above this print in scientific notation.
const LARGE: f64 = 1e15;
/// Non-zero magnitudes below this print in scientific notation.
const SMALL: f64 = 1e-6;

/// An `f64` for a message: `1e300`, `-2.5e-12`, `0.2`, `NaN`, `inf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && (a >= LARGE || (a != 0.0 && a < SMALL)) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// `x` ready for a message (see [`Num`]).
pub fn num(x: f64) -> Num {
    Num(x)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn huge_and_tiny_numbers_are_short() {
        assert_eq!(num(1e300).to_string(), "1e300");
        assert_eq!(num(-1e300).to_string(), "-1e300");
        assert_eq!(num(1.5e-300).to_string(), "1.5e-300");
        assert_eq!(num(f64::MAX).to_string(), "1.7976931348623157e308");
        assert_eq!(num(0.2).to_string(), "0.2");
        assert_eq!(num(-1.0).to_string(), "-1");
        assert_eq!(num(0.0).to_string(), "0");
        assert_eq!(num(1e9).to_string(), "1000000000");
        assert_eq!(num(f64::NAN).to_string(), "NaN");
        assert_eq!(num(f64::INFINITY).to_string(), "inf");
    }
}
