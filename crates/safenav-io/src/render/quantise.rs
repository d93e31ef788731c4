//! A fixed GIF palette of the colours an animation uses, and nearest-colour mapping onto it.
//!
//! The palette holds the drawing colours, their anti-aliasing blends with white (the background)
//! at 1/4, 1/2 and 3/4 and with the occupied-cell colour at 1/2, and a grey ramp for text and
//! outlines: fewer than 256 entries, so one index stays free for transparency. Every pixel maps
//! to its nearest entry (weighted RGB distance, ties to the lower index), memoised per colour, so
//! mapping is fast and deterministic.

use std::collections::HashMap;

use super::figure::Rgb;
use super::style::{FREE, INK, OCCUPIED};

/// At most this many opaque colours (index 255 is left for transparency).
const MAX_COLOURS: usize = 255;

/// The palette and a memo of the colours already mapped.
#[derive(Debug, Clone)]
pub(crate) struct Quantiser {
    colours: Vec<Rgb>,
    memo: HashMap<[u8; 3], u8>,
}

/// `a` moved toward `b` by `f` (0 = `a`, 1 = `b`), rounded.
pub(crate) fn blend(a: Rgb, b: Rgb, f: f64) -> Rgb {
    let mix = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * f).round() as u8;
    Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl Quantiser {
    /// A palette for drawings made of `cores` (plus white, ink and the occupied-cell colour,
    /// which are always in it), with their blends.
    pub(crate) fn new(cores: &[Rgb]) -> Self {
        let mut base: Vec<Rgb> = Vec::new();
        for &c in [FREE, INK, OCCUPIED].iter().chain(cores) {
            if !base.contains(&c) {
                base.push(c);
            }
        }
        let mut colours = base.clone();
        let mut add = |c: Rgb| {
            if !colours.contains(&c) {
                colours.push(c);
            }
        };
        for &c in &base {
            for f in [0.25, 0.5, 0.75] {
                add(blend(c, FREE, f));
            }
        }
        for &c in &base {
            add(blend(c, OCCUPIED, 0.5));
        }
        for i in 1..8 {
            add(blend(INK, FREE, f64::from(i) / 8.0));
        }
        colours.truncate(MAX_COLOURS);
        Self {
            colours,
            memo: HashMap::new(),
        }
    }

    /// The index no colour uses: mark pixels left unchanged by a frame.
    pub(crate) fn transparent(&self) -> u8 {
        self.colours.len() as u8
    }

    /// The palette as `r g b` bytes, the transparent entry (white) included.
    pub(crate) fn palette_bytes(&self) -> Vec<u8> {
        self.colours
            .iter()
            .chain(std::iter::once(&FREE))
            .flat_map(|c| [c.0, c.1, c.2])
            .collect()
    }

    /// The index of the entry nearest to `(r, g, b)`.
    pub(crate) fn index(&mut self, rgb: [u8; 3]) -> u8 {
        if let Some(&i) = self.memo.get(&rgb) {
            return i;
        }
        let d = |c: &Rgb| {
            let dr = i32::from(c.0) - i32::from(rgb[0]);
            let dg = i32::from(c.1) - i32::from(rgb[1]);
            let db = i32::from(c.2) - i32::from(rgb[2]);
            2 * dr * dr + 4 * dg * dg + 3 * db * db
        };
        let mut best = (0usize, i32::MAX);
        for (i, c) in self.colours.iter().enumerate() {
            let di = d(c);
            if di < best.1 {
                best = (i, di);
            }
        }
        let i = best.0 as u8;
        self.memo.insert(rgb, i);
        i
    }

    /// Maps RGBA pixels (opaque) to indices into `out`; where `reference` (RGBA pixels and their
    /// indices, for the same image) holds the same pixel, its index is reused without a lookup.
    pub(crate) fn map_pixels(
        &mut self,
        rgba: &[u8],
        reference: Option<(&[u8], &[u8])>,
        out: &mut Vec<u8>,
    ) {
        out.clear();
        out.reserve(rgba.len() / 4);
        let mut last: Option<([u8; 3], u8)> = None;
        let mut lookup = |px: &[u8]| {
            let rgb = [px[0], px[1], px[2]];
            match last {
                Some((c, idx)) if c == rgb => idx,
                _ => {
                    let idx = self.index(rgb);
                    last = Some((rgb, idx));
                    idx
                }
            }
        };
        match reference {
            Some((ref_rgba, ref_idx))
                if ref_rgba.len() == rgba.len() && ref_idx.len() * 4 == rgba.len() =>
            {
                // Blocks equal to the reference (most of them) are compared with one memcmp
                // and copied.
                const BLOCK: usize = 16;
                let blocks = rgba
                    .chunks(4 * BLOCK)
                    .zip(ref_rgba.chunks(4 * BLOCK))
                    .zip(ref_idx.chunks(BLOCK));
                for ((px, r), idx) in blocks {
                    if px == r {
                        out.extend_from_slice(idx);
                        continue;
                    }
                    for ((p, q), &i) in px.chunks_exact(4).zip(r.chunks_exact(4)).zip(idx) {
                        out.push(if p == q { i } else { lookup(p) });
                    }
                }
            }
            _ => out.extend(rgba.chunks_exact(4).map(lookup)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_holds_the_cores_exactly_and_leaves_a_transparent_index() {
        let red = Rgb(0xe8, 0x10, 0x10);
        let mut q = Quantiser::new(&[red, FREE]);
        let i = q.index([red.0, red.1, red.2]);
        assert_eq!(q.colours[usize::from(i)], red);
        let white = q.index([255, 255, 255]);
        assert_eq!(q.colours[usize::from(white)], FREE);
        assert!(q.colours.len() < 256);
        assert_eq!(usize::from(q.transparent()), q.colours.len());
        assert_eq!(q.palette_bytes().len(), 3 * (q.colours.len() + 1));
        // A half blend with white maps to its blend entry.
        let pink = blend(red, FREE, 0.5);
        let i = q.index([pink.0, pink.1, pink.2]);
        assert_eq!(q.colours[usize::from(i)], pink);
    }

    #[test]
    fn many_cores_are_truncated() {
        let cores: Vec<Rgb> = (0..200u8).map(|i| Rgb(i, 255 - i, i / 2)).collect();
        let q = Quantiser::new(&cores);
        assert_eq!(q.colours.len(), MAX_COLOURS);
        assert_eq!(q.transparent(), 255);
    }

    #[test]
    fn map_pixels_uses_the_reference() {
        let mut q = Quantiser::new(&[]);
        let rgba = [255, 255, 255, 255, 0x1a, 0x1a, 0x1a, 255];
        let mut out = Vec::new();
        q.map_pixels(&rgba, None, &mut out);
        assert_eq!(out.len(), 2);
        let fake = [7u8, 7];
        let mut out2 = Vec::new();
        q.map_pixels(&rgba, Some((&rgba, &fake)), &mut out2);
        assert_eq!(out2, vec![7, 7]);
    }
}
