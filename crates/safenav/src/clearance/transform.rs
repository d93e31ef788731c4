//! The exact distance transform behind [`super::ClearanceMap`]: a separable, linear-time lower
//! envelope of parabolas on a lattice of half-cell steps (see the module docs of `clearance`).

/// Writes into `out` the clearance of every cell centre: `scale * sqrt(d2)` with `d2` the squared
/// distance in half-cell units (so `scale = r / 2` gives metres).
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
    // virtual blocked row -1 below the map. Kept as u32 to halve the memory traffic.
    let mut below = vec![0u32; width * height];
    let mut last = vec![-1i64; width];
    for y in 0..height {
        let row = &blocked[y * width..(y + 1) * width];
        let dst = &mut below[y * width..(y + 1) * width];
        for x in 0..width {
            if row[x] {
                last[x] = y as i64;
            }
            dst[x] = (y as i64 - last[x]) as u32;
        }
    }
    // Pass 2 (rows top-down): rows up to the nearest blocked cell (virtual row H above), then per
    // row the squared vertical half-cell distance (2k - 1)^2 from the centre (2y + 1) to the
    // nearest blocked square in each column, and the lower envelope along the row.
    last.fill(height as i64);
    let mut vertical = vec![0.0f64; width];
    let mut edge = vec![0.0f64; width + 1];
    // The envelope, as parallel arrays: root position u (half cells), offset g = edge + u^2, the
    // edge value, and where each parabola starts to be the lowest.
    let mut env_u = vec![0.0f64; width + 1];
    let mut env_g = vec![0.0f64; width + 1];
    let mut env_edge = vec![0.0f64; width + 1];
    let mut env_from = vec![0.0f64; width + 2];
    for y in (0..height).rev() {
        let mask = &blocked[y * width..(y + 1) * width];
        let down = &below[y * width..(y + 1) * width];
        for ((v, (&m, &d)), l) in vertical
            .iter_mut()
            .zip(mask.iter().zip(down))
            .zip(last.iter_mut())
        {
            if m {
                *l = y as i64;
            }
            let k = (d as i64).min(*l - y as i64) as f64;
            let dv = (2.0 * k - 1.0).max(0.0);
            *v = dv * dv;
        }
        // Edges 0 and W border the virtual blocked columns outside the map.
        edge[0] = 0.0;
        edge[width] = 0.0;
        for (e, w) in edge[1..width].iter_mut().zip(vertical.windows(2)) {
            *e = w[0].min(w[1]);
        }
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
        let dst = &mut out[y * width..(y + 1) * width];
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

    proptest! {
        /// Bit for bit the brute-force exact clearance, on random grids of every density.
        #[test]
        fn exact_against_brute_force(
            w in 1usize..24,
            h in 1usize..24,
            density in 0.0f64..1.0,
            seed in any::<u64>(),
        ) {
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
        }
    }
}
