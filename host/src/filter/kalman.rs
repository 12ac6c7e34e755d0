//! The Kalman filters the trackers share: a 2-D constant-velocity filter for positions and a
//! 1-D one for headings (innovations wrapped to (-π, π]).

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};

use crate::geom::Vec2;

/// Position and velocity in the plane, with their covariance. Units: m, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantVelocity {
    x: Vector4<f32>,
    p: Matrix4<f32>,
}

impl ConstantVelocity {
    /// A state at `position` with `velocity`, standard deviations `pos_sigma` and `vel_sigma`.
    pub fn new(position: Vec2, velocity: Vec2, pos_sigma: f32, vel_sigma: f32) -> Self {
        let (a, b) = (pos_sigma * pos_sigma, vel_sigma * vel_sigma);
        Self {
            x: Vector4::new(position.x, position.y, velocity.x, velocity.y),
            p: Matrix4::from_diagonal(&Vector4::new(a, a, b, b)),
        }
    }

    /// Position, m.
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x[0], self.x[1])
    }

    /// Velocity, m/s.
    pub fn velocity(&self) -> Vec2 {
        Vec2::new(self.x[2], self.x[3])
    }

    /// Position standard deviation (larger axis), m.
    pub fn position_sigma(&self) -> f32 {
        self.p[(0, 0)].max(self.p[(1, 1)]).max(0.0).sqrt()
    }

    /// Advances `dt` seconds with white acceleration noise `accel_sigma` (m/s²) and a known
    /// velocity change `dv` (m/s) spread evenly over the interval.
    pub fn predict(&mut self, dt: f32, accel_sigma: f32, dv: Vec2) {
        if dt <= 0.0 {
            return;
        }
        let f = Matrix4::new(1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        self.x = f * self.x + Vector4::new(dv.x * dt / 2.0, dv.y * dt / 2.0, dv.x, dv.y);
        let q = accel_sigma * accel_sigma;
        let (dt2, dt3, dt4) = (dt * dt, dt * dt * dt / 2.0, dt * dt * dt * dt / 4.0);
        let qm =
            Matrix4::new(dt4, 0.0, dt3, 0.0, 0.0, dt4, 0.0, dt3, dt3, 0.0, dt2, 0.0, 0.0, dt3, 0.0, dt2) * q;
        self.p = f * self.p * f.transpose() + qm;
    }

    /// A bounce off the wall `normal · q = at` (`normal` a unit vector into the field, m): the
    /// position gone past it comes back at `restitution`'s share, the normal velocity turns
    /// round times `restitution`, the velocity along the tangent `normal.perp()` changes by
    /// `along_dv` (m/s); the covariance goes through the same linear map, and the along-wall
    /// velocity gains variance `along_sigma²` (m²/s²).
    pub fn reflect(&mut self, normal: Vec2, at: f32, restitution: f32, along_dv: f32, along_sigma: f32) {
        let n = Vector2::new(normal.x, normal.y);
        let t = Vector2::new(-normal.y, normal.x);
        let nn = n * n.transpose();
        let jp = Matrix2::identity() - nn * (1.0 + restitution);
        let jv = Matrix2::identity() - nn * (1.0 + restitution);
        let mut j = Matrix4::zeros();
        j.fixed_view_mut::<2, 2>(0, 0).copy_from(&jp);
        j.fixed_view_mut::<2, 2>(2, 2).copy_from(&jv);
        let offset = n * (at * (1.0 + restitution));
        self.x = j * self.x + Vector4::new(offset[0], offset[1], t[0] * along_dv, t[1] * along_dv);
        self.p = j * self.p * j.transpose();
        let q = t * t.transpose() * (along_sigma * along_sigma);
        let mut pv = self.p.fixed_view_mut::<2, 2>(2, 2);
        pv += q;
    }

    /// Adds `variance` (m²/s²) to each velocity component's: the motion became uncertain.
    pub fn add_velocity_variance(&mut self, variance: f32) {
        self.p[(2, 2)] += variance;
        self.p[(3, 3)] += variance;
    }

    /// Squared Mahalanobis distance of a position measurement `z` (standard deviation `sigma`).
    pub fn distance2(&self, z: Vec2, sigma: f32) -> f32 {
        let (y, s_inv) = self.innovation(z, sigma);
        s_inv.map_or(f32::INFINITY, |s| (y.transpose() * s * y)[0])
    }

    fn innovation(&self, z: Vec2, sigma: f32) -> (Vector2<f32>, Option<Matrix2<f32>>) {
        let h = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        let s = h * self.p * h.transpose() + Matrix2::identity() * (sigma * sigma);
        (Vector2::new(z.x, z.y) - h * self.x, s.try_inverse())
    }

    /// Corrects with a position measurement unless it lies beyond `gate` (squared Mahalanobis
    /// distance). Returns whether it was taken.
    pub fn correct(&mut self, z: Vec2, sigma: f32, gate: f32) -> bool {
        let h = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        let (y, Some(s_inv)) = self.innovation(z, sigma) else { return false };
        if (y.transpose() * s_inv * y)[0] > gate {
            return false;
        }
        let k = self.p * h.transpose() * s_inv;
        self.x += k * y;
        self.p = (Matrix4::identity() - k * h) * self.p;
        true
    }
}

/// A heading and its turn rate (rad, rad/s), with their covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heading {
    x: Vector2<f32>,
    p: Matrix2<f32>,
}

impl Heading {
    /// A heading `theta` at rest, standard deviation `sigma`.
    pub fn new(theta: f32, sigma: f32) -> Self {
        Self { x: Vector2::new(theta, 0.0), p: Matrix2::new(sigma * sigma, 0.0, 0.0, 25.0) }
    }

    /// Heading, rad in (-π, π].
    pub fn angle(&self) -> f32 {
        crate::geom::wrap(self.x[0])
    }

    /// Turn rate, rad/s.
    pub fn rate(&self) -> f32 {
        self.x[1]
    }

    /// Advances `dt` seconds with white angular acceleration noise `sigma` (rad/s²).
    pub fn predict(&mut self, dt: f32, sigma: f32) {
        if dt <= 0.0 {
            return;
        }
        let f = Matrix2::new(1.0, dt, 0.0, 1.0);
        self.x = f * self.x;
        self.x[0] = crate::geom::wrap(self.x[0]);
        let q = sigma * sigma;
        let qm = Matrix2::new(dt.powi(4) / 4.0, dt.powi(3) / 2.0, dt.powi(3) / 2.0, dt * dt) * q;
        self.p = f * self.p * f.transpose() + qm;
    }

    /// Corrects with a measured heading (standard deviation `sigma`), the innovation wrapped.
    pub fn correct(&mut self, z: f32, sigma: f32) {
        let y = crate::geom::wrap(z - self.x[0]);
        let s = self.p[(0, 0)] + sigma * sigma;
        let k = Vector2::new(self.p[(0, 0)], self.p[(1, 0)]) / s;
        self.x += k * y;
        self.x[0] = crate::geom::wrap(self.x[0]);
        let kh = Matrix2::new(k[0], 0.0, k[1], 0.0);
        self.p = (Matrix2::identity() - kh) * self.p;
    }
}
