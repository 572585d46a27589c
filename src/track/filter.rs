//! The Kalman filter of one track: constant velocity in the ground plane, state
//! x = (east, north, v_east, v_north) in metres and m/s, driven by white acceleration of
//! spectral density q (m²/s³) on each axis. Every measurement the tracker makes is a scalar
//! linear one, z = h·x + noise: a plot's position as two (along the line of sight and across
//! it, where its errors are independent: range and bearing), a radial velocity as one
//! (h = (0, 0, u)). So one update serves them all, and their normalised innovations add up to
//! the joint one the manoeuvre detector watches.

// 4×4 matrix algebra: index loops read as the formulas do.
#![allow(clippy::needless_range_loop)]

/// State and covariance at a time.
#[derive(Clone, Debug, PartialEq)]
pub struct Kalman {
    /// (east m, north m, v_east m/s, v_north m/s), over ground.
    pub x: [f64; 4],
    /// Its covariance.
    pub p: [[f64; 4]; 4],
    /// The time they hold for, seconds.
    pub t_s: f64,
}

impl Kalman {
    /// A track started at a position (variance `pos_var` m² on each axis) with a velocity
    /// (variance `vel_var` (m/s)² on each axis).
    pub fn new(t_s: f64, position: [f64; 2], velocity: [f64; 2], pos_var: f64, vel_var: f64) -> Self {
        let mut p = [[0.0; 4]; 4];
        p[0][0] = pos_var;
        p[1][1] = pos_var;
        p[2][2] = vel_var;
        p[3][3] = vel_var;
        Kalman { x: [position[0], position[1], velocity[0], velocity[1]], p, t_s }
    }

    /// Moves the state on to time `t_s` (never back), process noise `q`.
    pub fn predict(&mut self, t_s: f64, q: f64) {
        let dt = t_s - self.t_s;
        if dt <= 0.0 {
            return;
        }
        self.x[0] += dt * self.x[2];
        self.x[1] += dt * self.x[3];
        let p = self.p;
        let mut n = [[0.0; 4]; 4];
        // P' = F P Fᵀ with F = [I dt·I; 0 I].
        for i in 0..4 {
            for j in 0..4 {
                let row = |r: usize, c: usize| if r < 2 { p[r][c] + dt * p[r + 2][c] } else { p[r][c] };
                n[i][j] = if j < 2 { row(i, j) + dt * row(i, j + 2) } else { row(i, j) };
            }
        }
        let (q11, q12, q22) = (q * dt.powi(3) / 3.0, q * dt * dt / 2.0, q * dt);
        for a in 0..2 {
            n[a][a] += q11;
            n[a][a + 2] += q12;
            n[a + 2][a] += q12;
            n[a + 2][a + 2] += q22;
        }
        self.p = n;
        self.t_s = t_s;
    }

    /// The state as predicted to `t_s`, this one unchanged.
    pub fn predicted(&self, t_s: f64, q: f64) -> Kalman {
        let mut k = self.clone();
        k.predict(t_s, q);
        k
    }

    /// h·x, the measurement the state predicts.
    pub fn expect(&self, h: [f64; 4]) -> f64 {
        (0..4).map(|i| h[i] * self.x[i]).sum()
    }

    /// h·P·hᵀ, the variance of that prediction.
    pub fn variance(&self, h: [f64; 4]) -> f64 {
        let ph = self.p_h(h);
        (0..4).map(|i| h[i] * ph[i]).sum()
    }

    fn p_h(&self, h: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| (0..4).map(|j| self.p[i][j] * h[j]).sum())
    }

    /// Takes in z = h·x + noise of variance r; its normalised innovation squared.
    pub fn update(&mut self, h: [f64; 4], z: f64, r: f64) -> f64 {
        let ph = self.p_h(h);
        let s = (0..4).map(|i| h[i] * ph[i]).sum::<f64>() + r;
        let nu = z - self.expect(h);
        let gain: [f64; 4] = std::array::from_fn(|i| ph[i] / s);
        for i in 0..4 {
            self.x[i] += gain[i] * nu;
        }
        // P − K S Kᵀ, kept symmetric.
        for i in 0..4 {
            for j in 0..4 {
                self.p[i][j] -= gain[i] * ph[j];
            }
        }
        for i in 0..4 {
            for j in 0..i {
                let m = (self.p[i][j] + self.p[j][i]) / 2.0;
                self.p[i][j] = m;
                self.p[j][i] = m;
            }
        }
        nu * nu / s
    }

    /// Position, metres east and north.
    pub fn position(&self) -> [f64; 2] {
        [self.x[0], self.x[1]]
    }

    /// Velocity over ground, m/s east and north.
    pub fn velocity(&self) -> [f64; 2] {
        [self.x[2], self.x[3]]
    }
}

/// The measurement rows of a position seen along unit line of sight `u` (east, north):
/// along it (range) and across it (bearing).
pub(crate) fn position_rows(u: [f64; 2]) -> ([f64; 4], [f64; 4]) {
    ([u[0], u[1], 0.0, 0.0], [u[1], -u[0], 0.0, 0.0])
}

/// The measurement row of the velocity along `u`.
pub(crate) fn radial_row(u: [f64; 2]) -> [f64; 4] {
    [0.0, 0.0, u[0], u[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A target at 5 m/s east, seen every 2.5 s with 20 m noise-free positions: the filter's
    /// velocity converges to the truth (to within a millimetre a second after 40 scans), and
    /// one noise-free radial velocity pins that component at once.
    #[test]
    fn converges_on_a_straight_track() {
        let mut k = Kalman::new(0.0, [0.0, 1000.0], [0.0, 0.0], 400.0, 100.0);
        for i in 1..=40 {
            let t = i as f64 * 2.5;
            k.predict(t, 0.01);
            let u = [0.0, 1.0];
            let (along, across) = position_rows(u);
            k.update(along, 1000.0, 400.0);
            k.update(across, 5.0 * t, 400.0);
        }
        assert!((k.velocity()[0] - 5.0).abs() < 1e-3, "{:?}", k.velocity());
        let mut d = Kalman::new(0.0, [0.0, 1000.0], [0.0, 0.0], 400.0, 100.0);
        d.update(radial_row([0.0, 1.0]), 3.0, 1e-6);
        assert!((d.velocity()[1] - 3.0).abs() < 1e-3);
    }
}
