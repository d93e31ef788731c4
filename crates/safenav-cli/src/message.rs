//! Error messages fit on a line: numbers that Rust printed in full decimal (an `f64` of 1e300
//! prints as 301 digits) are rewritten in scientific notation.
//!
//! The loaders and the CLI format their own numbers with `safenav_io::num`; this is the net for
//! messages that come from elsewhere (the library's parameter errors), applied where every
//! error is printed.

/// A run of digits (with an optional fraction) at least this long is rewritten; shorter ones,
/// including every `u64` (at most 20 digits) and every `f64` Rust prints with its shortest
/// round-trip digits (at most 17 significant), are left exactly as they are.
const LONG_NUMBER_CHARS: usize = 25;

/// `text` with every decimal number of [`LONG_NUMBER_CHARS`] characters or more in scientific
/// notation (`1e300`, `1.5e-300`).
pub fn shorten_long_numbers(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.'));
        if !starts_number {
            let ch = text[i..].chars().next().unwrap_or_default();
            out.push(ch);
            i += ch.len_utf8().max(1);
            continue;
        }
        let start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < bytes.len() && bytes[i] == b'.' && bytes[i + 1].is_ascii_digit() {
            i += 1;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
        }
        let token = &text[start..i];
        match token.parse::<f64>() {
            Ok(x) if token.len() >= LONG_NUMBER_CHARS && x.is_finite() => {
                out.push_str(&format!("{x:e}"));
            }
            _ => out.push_str(token),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::shorten_long_numbers;

    #[test]
    fn long_numbers_become_scientific_and_the_rest_stays() {
        let huge = format!("radius {} m", 1e300);
        assert_eq!(shorten_long_numbers(&huge), "radius 1e300 m");
        let tiny = format!("got {}, expected more", 1.5e-300);
        assert_eq!(shorten_long_numbers(&tiny), "got 1.5e-300, expected more");
        let neg = format!("x = {}", -1e40);
        assert_eq!(shorten_long_numbers(&neg), "x = -1e40");
        for kept in [
            "18446744073709551615 prediction steps exceed the limit of 10000",
            "clearance 0.300 m < robot radius 5.000 m",
            "dno 0.30000000000000004 m, cell (1, 1), v2.0, x1e300",
            "safenav: error: m.txt:3: row 3 has 7 cells, expected 20",
            "caf\u{e9} 123",
        ] {
            assert_eq!(shorten_long_numbers(kept), kept);
        }
    }
}
