//! The exact distance transform behind [`super::ClearanceMap`]: a separable, linear-time lower
//! envelope of parabolas on a lattice of half-cell steps (see the module docs of `clearance`).

/// Edges scanned on each side of a cell before a row falls back to the envelope: a cell whose
/// nearest blocked square is within `SCAN_EDGES + 1/2` cells (any cell of a cluttered map) is
/// resolved by a fixed, branch-free and vectorisable scan of its `2 * SCAN_EDGES` nearest edges.
const SCAN_EDGES: usize = 8;

/// The scan's first stage: enough for a row of a cluttered map (every cell within 3.5 cells of a
/// blocked square), checked before the rest of the scan.
const SCAN_FIRST_EDGES: usize = 3;

/// Rows that go straight to the envelope after a row the scan could not resolve (open maps:
/// the scan would be wasted on most rows), before the scan is tried again.
const SCAN_BACKOFF_ROWS: usize = 16;

/// Writes into `out` the clearance of every cell centre: `scale * sqrt(d2)` with `d2` the squared
/// distance in half-cell units (so `scale = r / 2` gives metres).
///
/// Each row is first tried with a short scan of the nearest edges (see [`SCAN_EDGES`]); only a
/// row with a cell farther from every blocked square goes through the lower envelope, whose
/// construction (a data-dependent stack with a division per parabola) is the slow part.
///
/// `blocked` and `out` are row-major with `width * height` entries.
pub(crate) fn distance_transform(
    width: usize,
    height: usize,
    blocked: &[bool],
    scale: f64,
    out: &mut [f64],
) {
    debug_assert_eq!(blocked.len(), width * height);
    debug_assert_eq!(out.len(), width * height);
    // Pass 1 (rows bottom-up): per column, rows down to the nearest blocked cell, counting the
    // virtual blocked row -1 below the map. Kept as u32 to halve the memory traffic, and written
    // as selects (no branch on the cell, which a cluttered map would mispredict), which the
    // compiler vectorises.
    let mut below = vec![0u32; width * height];
    // The last blocked row at or below, plus one (0: the virtual row -1).
    let mut last = vec![0u32; width];
    for y in 0..height {
        let row = &blocked[y * width..(y + 1) * width];
        let dst = &mut below[y * width..(y + 1) * width];
        let y1 = y as u32 + 1;
        for ((d, &b), l) in dst.iter_mut().zip(row).zip(last.iter_mut()) {
            let v = if b { y1 } else { *l };
            *l = v;
            *d = y1 - v;
        }
    }
    // Pass 2 (rows top-down): rows up to the nearest blocked cell (virtual row H above), then per
    // row the squared vertical half-cell distance (2k - 1)^2 from the centre (2y + 1) to the
    // nearest blocked square in each column, and the lower envelope along the row.
    last.fill(height as u32);
    let mut vertical = vec![0.0f64; width];
    // Edge e at `edge[SCAN_EDGES + e]`, infinite padding on both sides for the scan.
    let mut edge_pad = vec![f64::INFINITY; width + 1 + 2 * SCAN_EDGES];
    let mut near = vec![0.0f64; width];
    let mut backoff = 0usize;
    // The envelope, as parallel arrays: root position u (half cells), offset g = edge + u^2, the
    // edge value, and where each parabola starts to be the lowest.
    let mut env_u = vec![0.0f64; width + 1];
    let mut env_g = vec![0.0f64; width + 1];
    let mut env_edge = vec![0.0f64; width + 1];
    let mut env_from = vec![0.0f64; width + 2];
    for y in (0..height).rev() {
        let mask = &blocked[y * width..(y + 1) * width];
        let down = &below[y * width..(y + 1) * width];
        let yu = y as u32;
        for ((v, (&m, &d)), l) in vertical
            .iter_mut()
            .zip(mask.iter().zip(down))
            .zip(last.iter_mut())
        {
            let above = if m { yu } else { *l };
            *l = above;
            let k = d.min(above - yu);
            // 2k - 1, or 0 on a blocked cell; below 2^31 (k <= height), so through i32, whose
            // conversion to f64 vectorises.
            let dv = (2 * k).saturating_sub(1) as i32 as f64;
            *v = dv * dv;
        }
        // Edges 0 and W border the virtual blocked columns outside the map.
        let edge = &mut edge_pad[SCAN_EDGES..SCAN_EDGES + width + 1];
        edge[0] = 0.0;
        edge[width] = 0.0;
        for (e, w) in edge[1..width].iter_mut().zip(vertical.windows(2)) {
            *e = w[0].min(w[1]);
        }
        let dst = &mut out[y * width..(y + 1) * width];
        if backoff == 0 {
            // The scan: cell x's centre is 2k + 1 half cells from edges x - k and x + 1 + k.
            // Every value is an integer below 2^53, so the sums and minima are exact and agree
            // bit for bit with the envelope's.
            near.copy_from_slice(&vertical);
            let mut resolved = false;
            let mut k0 = 0;
            // In two stages: a cluttered row is final after the first few edges.
            for k1 in [SCAN_FIRST_EDGES, SCAN_EDGES] {
                for k in k0..k1 {
                    let du2 = ((2 * k + 1) * (2 * k + 1)) as f64;
                    let left = &edge_pad[SCAN_EDGES - k..SCAN_EDGES - k + width];
                    let right = &edge_pad[SCAN_EDGES + 1 + k..SCAN_EDGES + 1 + k + width];
                    for ((d, &l), &r) in near.iter_mut().zip(left).zip(right) {
                        let c = du2 + if l < r { l } else { r };
                        *d = if c < *d { c } else { *d };
                    }
                }
                k0 = k1;
                // Edges farther out are at least (2 k1 + 1)^2 away: a value up to that is final.
                let limit = ((2 * k1 + 1) * (2 * k1 + 1)) as f64;
                let worst = near.iter().fold(0.0f64, |m, &d| if d > m { d } else { m });
                if worst <= limit {
                    resolved = true;
                    break;
                }
            }
            if resolved {
                for (v, &d2) in dst.iter_mut().zip(&near) {
                    *v = scale * d2.sqrt();
                }
                continue;
            }
            backoff = SCAN_BACKOFF_ROWS;
        } else {
            backoff -= 1;
        }
        let edge = &edge_pad[SCAN_EDGES..SCAN_EDGES + width + 1];
        let mut n = 0usize;
        env_u[0] = 0.0;
        env_g[0] = edge[0];
        env_edge[0] = edge[0];
        env_from[0] = f64::NEG_INFINITY;
        env_from[1] = f64::INFINITY;
        let mut uq = 0.0f64;
        for &eq in &edge[1..] {
            uq += 2.0;
            let gq = eq + uq * uq;
            loop {
                // Intersection s = (g_q - g_n) / (2 (u_q - u_n)); compared without dividing.
                let num = gq - env_g[n];
                let den = 2.0 * (uq - env_u[n]);
                if n > 0 && num <= env_from[n] * den {
                    n -= 1;
                } else {
                    n += 1;
                    env_u[n] = uq;
                    env_g[n] = gq;
                    env_edge[n] = eq;
                    env_from[n] = num / den;
                    env_from[n + 1] = f64::INFINITY;
                    break;
                }
            }
        }
        let mut j = 0usize;
        let mut p = -1.0f64;
        for (v, &own) in dst.iter_mut().zip(vertical.iter()) {
            p += 2.0;
            while env_from[j + 1] < p {
                j += 1;
            }
            let du = p - env_u[j];
            let d2 = (du * du + env_edge[j]).min(own);
            *v = scale * d2.sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// The exact squared half-cell distance from the centre of `(x, y)` to the nearest blocked
    /// square or the outside, by brute force.
    fn brute_d2(w: usize, h: usize, blocked: &[bool], x: usize, y: usize) -> f64 {
        let (xi, yi) = (x as i64, y as i64);
        let outside = (2 * xi + 1)
            .min(2 * (w as i64 - xi) - 1)
            .min(2 * yi + 1)
            .min(2 * (h as i64 - yi) - 1);
        let mut best = outside * outside;
        for (b, _) in blocked.iter().enumerate().filter(|(_, blocked)| **blocked) {
            let (bx, by) = ((b % w) as i64, (b / w) as i64);
            let dx = (2 * (xi - bx).abs() - 1).max(0);
            let dy = (2 * (yi - by).abs() - 1).max(0);
            best = best.min(dx * dx + dy * dy);
        }
        best as f64
    }

    /// The transform of a random grid against the brute force, bit for bit.
    fn check_random(w: usize, h: usize, density: f64, seed: u64) -> Result<(), TestCaseError> {
        let mut state = seed | 1;
        let blocked: Vec<bool> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                ((state >> 11) as f64 / (1u64 << 53) as f64) < density
            })
            .collect();
        let scale = 0.5 * 0.05;
        let mut out = vec![0.0; w * h];
        distance_transform(w, h, &blocked, scale, &mut out);
        for y in 0..h {
            for x in 0..w {
                let want = scale * brute_d2(w, h, &blocked, x, y).sqrt();
                prop_assert_eq!(out[y * w + x].to_bits(), want.to_bits(), "({}, {})", x, y);
            }
        }
        Ok(())
    }

    proptest! {
        /// Bit for bit the brute-force exact clearance, on random grids of every density.
        #[test]
        fn exact_against_brute_force(
            w in 1usize..24,
            h in 1usize..24,
            density in 0.0f64..1.0,
            seed in any::<u64>(),
        ) {
            check_random(w, h, density, seed)?;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Sparse grids wider and taller than the scan reaches: rows resolved by the scan, rows
        /// that fall back to the envelope, and the scan tried again after its back-off, mixed in
        /// one map.
        #[test]
        fn exact_on_sparse_grids_beyond_the_scan(
            w in 1usize..72,
            h in 1usize..72,
            density in 0.0f64..0.12,
            seed in any::<u64>(),
        ) {
            check_random(w, h, density, seed)?;
        }
    }
}
