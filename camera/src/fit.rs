//! Fitting a camera to known field points: Levenberg–Marquardt on the reprojection error.
//!
//! Fitted: the focal length (fx = fy), the principal point, k1 and k2, the camera's position and
//! rotation. Points all on one plane cannot tell the focal length from the camera's height
//! (a frontal view of a plane only gives their ratio), so when every point has the same height
//! the camera's height is held at the initial guess; points at two heights (the field and a
//! robot's top, say) free it.

use glam::{Vec2, Vec3};
use nalgebra::{DMatrix, DVector};

use crate::Camera;

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FitError(pub String);

/// How well a fit did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitReport {
    /// Root-mean-square reprojection error, px.
    pub rms_px: f32,
    /// Largest reprojection error, px.
    pub max_px: f32,
    /// Iterations run.
    pub iterations: u32,
    /// Whether the camera's height was held (all points at one height).
    pub height_held: bool,
}

const N: usize = 11;

/// A fit whose root-mean-square reprojection error is over this is refused, px: the points do
/// not fit one camera (wrong pixels, or points mixed up).
pub const MAX_RMS_PX: f32 = 5.0;
/// Field points nearer each other than this are one point, m.
const SAME_POINT_M: f32 = 1e-3;
/// Field points whose spread across their main line is under this lie on one line, m.
const LINE_SPREAD_M: f32 = 0.02;

fn to_params(c: &Camera) -> [f64; N] {
    let [x, y, z] = c.position;
    let [a, b, g] = c.rotation;
    [c.fx, c.cx, c.cy, c.k1, c.k2, x, y, z, a, b, g].map(f64::from)
}

fn from_params(base: &Camera, p: &[f64]) -> Camera {
    let f = |i: usize| p[i] as f32;
    Camera {
        fx: f(0),
        fy: f(0),
        cx: f(1),
        cy: f(2),
        k1: f(3),
        k2: f(4),
        position: [f(5), f(6), f(7)],
        rotation: [f(8), f(9), f(10)],
        ..*base
    }
}

fn residuals(base: &Camera, p: &[f64], points: &[(Vec3, Vec2)]) -> DVector<f64> {
    let c = from_params(base, p);
    let mut r = DVector::zeros(points.len() * 2);
    for (i, (w, px)) in points.iter().enumerate() {
        // A point behind the camera costs a lot but stays finite, so the search can leave.
        let e = c.project(*w).map_or(Vec2::splat(1e4), |q| q - *px);
        r[2 * i] = f64::from(e.x);
        r[2 * i + 1] = f64::from(e.y);
    }
    r
}

/// Fits a camera to `points` (field point in m, with its height; pixel seen), starting from
/// `initial` (its image size is kept).
///
/// # Errors
/// Fewer than 6 points, or fewer than 6 distinct field points, field points on one line,
/// non-finite input, a fit that does not converge to a finite camera, or one whose
/// root-mean-square error is over [`MAX_RMS_PX`] (the worst points named).
pub fn fit(initial: &Camera, points: &[(Vec3, Vec2)]) -> Result<(Camera, FitReport), FitError> {
    if points.len() < 6 {
        return Err(FitError(format!("{} points given: the fit needs at least 6", points.len())));
    }
    if let Some((w, px)) = points.iter().find(|(w, px)| !w.is_finite() || !px.is_finite()) {
        return Err(FitError(format!("point {w} at pixel {px} is not finite")));
    }
    let mut distinct: Vec<Vec3> = Vec::new();
    for (w, _) in points {
        if distinct.iter().all(|d| d.distance(*w) >= SAME_POINT_M) {
            distinct.push(*w);
        }
    }
    if distinct.len() < 6 {
        return Err(FitError(format!(
            "only {} distinct field points among the {} given: the fit needs at least 6",
            distinct.len(),
            points.len()
        )));
    }
    // The spread of the field points across their main direction (the smaller eigenvalue of
    // their covariance in x, y): a line of points cannot fix a camera.
    let n = distinct.len() as f32;
    let mean = distinct.iter().copied().sum::<Vec3>() / n;
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for d in &distinct {
        let (x, y) = (d.x - mean.x, d.y - mean.y);
        (a, b, c) = (a + x * x / n, b + x * y / n, c + y * y / n);
    }
    let small = (a + c) / 2.0 - (((a - c) / 2.0).powi(2) + b * b).sqrt();
    if small.max(0.0).sqrt() < LINE_SPREAD_M {
        return Err(FitError(format!(
            "the field points lie on one line (spread across it {:.4} m, under {LINE_SPREAD_M} m): no camera fits that",
            small.max(0.0).sqrt()
        )));
    }
    let z0 = points[0].0.z;
    let height_held = points.iter().all(|(w, _)| (w.z - z0).abs() < 1e-6);
    let free: Vec<usize> = (0..N).filter(|&i| !(height_held && i == 7)).collect();
    let mut p = to_params(initial);
    let cost = |p: &[f64]| residuals(initial, p, points).norm_squared();
    let mut current = cost(&p);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for _ in 0..200 {
        iterations += 1;
        let r = residuals(initial, &p, points);
        let mut j = DMatrix::zeros(r.len(), free.len());
        for (col, &k) in free.iter().enumerate() {
            // The model runs in f32: steps large enough to stand above its rounding.
            let h = 1e-3 * p[k].abs().max(0.1);
            let (mut a, mut b) = (p, p);
            a[k] += h;
            b[k] -= h;
            let d = (residuals(initial, &a, points) - residuals(initial, &b, points)) / (2.0 * h);
            j.set_column(col, &d);
        }
        let jt = j.transpose();
        let jtj = &jt * &j;
        let g = &jt * &r;
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for i in 0..free.len() {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-9);
            }
            let Some(delta) = a.lu().solve(&(-&g)) else { break };
            let mut trial = p;
            for (col, &k) in free.iter().enumerate() {
                trial[k] += delta[col];
            }
            let c = cost(&trial);
            if c < current {
                let gain = current - c;
                p = trial;
                current = c;
                lambda = (lambda / 3.0).max(1e-12);
                improved = gain > 1e-12 * current.max(1e-12);
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    let camera = from_params(initial, &p);
    camera.validate().map_err(|e| FitError(format!("the fit diverged: {e}")))?;
    let errs: Vec<f32> = points
        .iter()
        .map(|(w, px)| camera.project(*w).map_or(f32::INFINITY, |q| (q - *px).length()))
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f32>() / errs.len() as f32).sqrt();
    let max = errs.iter().copied().fold(0.0, f32::max);
    if !rms.is_finite() {
        return Err(FitError("the fit left points behind the camera".into()));
    }
    if rms > MAX_RMS_PX {
        let mut worst: Vec<(usize, f32)> = errs.iter().copied().enumerate().collect();
        worst.sort_by(|x, y| y.1.total_cmp(&x.1));
        let named: Vec<String> = worst.iter().take(3).map(|(i, e)| format!("point[{i}] {e:.1} px")).collect();
        return Err(FitError(format!(
            "no camera fits these points: rms {rms:.1} px (over {MAX_RMS_PX} px); worst {}",
            named.join(", ")
        )));
    }
    Ok((camera, FitReport { rms_px: rms, max_px: max, iterations, height_held }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth() -> Camera {
        Camera {
            fx: 585.0,
            fy: 585.0,
            cx: 326.0,
            cy: 236.0,
            k1: -0.11,
            k2: 0.015,
            position: [0.04, -0.03, 2.9],
            rotation: [3.10, 0.04, -0.02],
            ..Camera::overhead_default()
        }
    }

    /// Field points on a grid, on the ground and on robot tops, with their pixels (noisy).
    fn points(cam: &Camera, heights: &[f32], noise_px: f32) -> Vec<(Vec3, Vec2)> {
        let mut out = Vec::new();
        let mut k = 0u32;
        for &h in heights {
            for i in -3..=3 {
                for j in -2..=2 {
                    let w = Vec3::new(i as f32 * 0.4, j as f32 * 0.3, h);
                    let px = cam.project(w).expect("in view");
                    // A deterministic jitter in [-noise, noise].
                    k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                    let a = (k >> 16) as f32 / 65_536.0 * 2.0 - 1.0;
                    let b = (k & 0xFFFF) as f32 / 65_536.0 * 2.0 - 1.0;
                    out.push((w, px + Vec2::new(a, b) * noise_px));
                }
            }
        }
        out
    }

    #[test]
    fn recovers_a_camera_from_points_at_two_heights() {
        let t = truth();
        let (c, rep) = fit(&Camera::overhead_default(), &points(&t, &[0.0, 0.15], 0.3)).expect("fits");
        assert!(!rep.height_held);
        assert!(rep.rms_px < 0.4, "{rep:?}");
        // Maps pixels back to the field within a few millimetres everywhere.
        for &(x, y) in &[(0.0, 0.0), (1.3, 0.7), (-1.3, -0.7), (0.6, -0.4)] {
            let px = t.project(Vec3::new(x, y, 0.0)).expect("in view");
            let back = c.unproject(px, 0.0).expect("on the field");
            assert!((back - Vec2::new(x, y)).length() < 0.004, "({x}, {y}) -> {back}");
        }
    }

    #[test]
    fn ground_points_alone_hold_the_height() {
        let t = truth();
        let init = Camera { position: [0.0, 0.0, 2.9], ..Camera::overhead_default() };
        let (_, rep) = fit(&init, &points(&t, &[0.0], 0.0)).expect("fits");
        assert!(rep.height_held && rep.rms_px < 0.05, "{rep:?}");
    }

    #[test]
    fn degenerate_points_are_refused() {
        let good = points(&truth(), &[0.0], 0.0);
        // Six copies of one point.
        let same = vec![good[0]; 6];
        let e = fit(&Camera::overhead_default(), &same).expect_err("identical");
        assert!(e.0.contains("only 1 distinct"), "{e}");
        // Seven points on one line.
        let line: Vec<_> = good.iter().copied().filter(|(w, _)| w.y == 0.0).collect();
        assert!(line.len() >= 7);
        let e = fit(&Camera::overhead_default(), &line).expect_err("collinear");
        assert!(e.0.contains("one line"), "{e}");
        // Pixels that belong to no camera.
        let mut k = 7u32;
        let random: Vec<_> = good
            .iter()
            .map(|(w, _)| {
                k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                (*w, Vec2::new((k >> 20) as f32 % 640.0, (k & 0xFFFF) as f32 % 480.0))
            })
            .collect();
        let e = fit(&Camera::overhead_default(), &random).expect_err("random");
        assert!(e.0.contains("no camera fits") && e.0.contains("worst point["), "{e}");
    }

    #[test]
    fn too_few_points_are_refused() {
        let e = fit(&Camera::overhead_default(), &points(&truth(), &[0.0], 0.0)[..5]).expect_err("five");
        assert!(e.0.contains("at least 6"), "{e}");
    }
}
