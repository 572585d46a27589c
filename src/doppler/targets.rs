//! Targets from one scan of video: threshold and connected components in polar coordinates
//! (sweep × range cell, wrapping in azimuth), each with the range cell of its peak and the
//! run of sweeps that crossed that cell; and association from scan to scan under stable ids.

/// One extracted target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// Range cell of the strongest sample.
    pub cell: usize,
    /// First sweep (index into the scan) of the run crossing `cell` above threshold.
    pub first_sweep: usize,
    /// Sweeps in that run (M); it may wrap past the scan's last sweep.
    pub sweeps: usize,
    /// Sweep at the run's centre.
    pub centre_sweep: usize,
    /// The strongest sample at the cell.
    pub peak: u8,
}

/// Connected components (4-neighbour) of samples ≥ `threshold` in `video[sweep][cell]`, the
/// sweeps of one rotation in order (the last is adjacent to the first). Components smaller
/// than `min_samples` are dropped as clutter specks.
pub fn extract(video: &[&[u8]], threshold: u8, min_samples: usize) -> Vec<Detection> {
    let k_n = video.len();
    if k_n == 0 {
        return Vec::new();
    }
    let n_n = video[0].len();
    let mut label = vec![u32::MAX; k_n * n_n];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for k0 in 0..k_n {
        for n0 in 0..n_n {
            if video[k0][n0] < threshold || label[k0 * n_n + n0] != u32::MAX {
                continue;
            }
            let id = out.len() as u32;
            let mut size = 0;
            let (mut peak, mut peak_at) = (0u8, (k0, n0));
            label[k0 * n_n + n0] = id;
            stack.push((k0, n0));
            while let Some((k, n)) = stack.pop() {
                size += 1;
                if video[k][n] > peak {
                    peak = video[k][n];
                    peak_at = (k, n);
                }
                let neighbours = [((k + k_n - 1) % k_n, n), ((k + 1) % k_n, n), (k, n.wrapping_sub(1)), (k, n + 1)];
                for (kk, nn) in neighbours {
                    if nn < n_n && video[kk][nn] >= threshold && label[kk * n_n + nn] == u32::MAX {
                        label[kk * n_n + nn] = id;
                        stack.push((kk, nn));
                    }
                }
            }
            out.push((size, peak, peak_at));
        }
    }
    out.into_iter()
        .filter(|(size, _, _)| *size >= min_samples)
        .map(|(_, peak, (k, n))| {
            // The run of sweeps through the peak at its cell, both ways round the scan.
            let mut back = 0;
            while back + 1 < k_n && video[(k + k_n - back - 1) % k_n][n] >= threshold {
                back += 1;
            }
            let mut ahead = 0;
            while back + ahead + 1 < k_n && video[(k + ahead + 1) % k_n][n] >= threshold {
                ahead += 1;
            }
            let sweeps = back + ahead + 1;
            let first = (k + k_n - back) % k_n;
            Detection { cell: n, first_sweep: first, sweeps, centre_sweep: (first + sweeps / 2) % k_n, peak }
        })
        .collect()
}

/// A target followed from scan to scan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Kept from scan to scan while associated.
    pub id: u32,
    /// Range, metres.
    pub range_m: f64,
    /// True bearing, degrees.
    pub bearing_deg: f64,
}

/// Gives each position (range, true bearing) the id of the nearest track of the previous scan
/// within `gate_m`, each track used once, nearest pairs first; the rest get new ids.
pub fn associate(previous: &[Track], now: &[(f64, f64)], gate_m: f64, next_id: &mut u32) -> Vec<Track> {
    let xy = |r: f64, b: f64| (r * b.to_radians().sin(), r * b.to_radians().cos());
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, &(r, b)) in now.iter().enumerate() {
        let (x, y) = xy(r, b);
        for (j, t) in previous.iter().enumerate() {
            let (tx, ty) = xy(t.range_m, t.bearing_deg);
            let d = (x - tx).hypot(y - ty);
            if d <= gate_m {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut ids: Vec<Option<u32>> = vec![None; now.len()];
    let mut used = vec![false; previous.len()];
    for (_, i, j) in pairs {
        if ids[i].is_none() && !used[j] {
            ids[i] = Some(previous[j].id);
            used[j] = true;
        }
    }
    now.iter()
        .zip(ids)
        .map(|(&(range_m, bearing_deg), id)| {
            let id = id.unwrap_or_else(|| {
                *next_id += 1;
                *next_id
            });
            Track { id, range_m, bearing_deg }
        })
        .collect()
}
