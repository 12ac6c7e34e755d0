//! Rendering camera frames: the field seen from above through the calibrated camera model
//! (lens distortion included), with the robots' markers, uneven light and pixel noise, as YUYV,
//! so that the host's whole pixel pipeline runs in tests.

use camera::{
    Camera,
    pattern::{CARPET_RGB, ColorClass, Pattern, ROBOT_TOP_RGB, WHITE_RGB},
};
use glam::{Vec2, Vec3};
use proto::msg::TeamColor;
use rand::{Rng, SeedableRng};
use rand_pcg::{Pcg64, Pcg64Mcg};
use rapier2d::prelude::Vector;

use crate::{BallState, FieldGeometry, RobotState, SimConfig, robot::covers};

/// The seed of the pixel noise drawn once per renderer (which part of it a frame gets is the
/// renderer's stream's draw).
const NOISE_SEED: u64 = 0x5EED_0FC0_FFEE;

/// How frames are rendered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderConfig {
    /// The camera (image size, lens, pose).
    pub camera: Camera,
    /// The markers on the patterned team's robots.
    pub pattern: Pattern,
    /// The team whose robots carry id patches (ours); the other carries team markers only.
    pub patterned_team: TeamColor,
    /// Brightness at the image centre and at its corners (uneven light), factors on RGB.
    pub light_centre: f32,
    /// See `light_centre`.
    pub light_corner: f32,
    /// Pixel noise: each channel of each pixel moves by up to this much, uniform, levels.
    pub noise: u8,
}

impl Default for RenderConfig {
    fn default() -> Self {
        Self {
            camera: Camera::overhead_default(),
            pattern: Pattern::default(),
            patterned_team: TeamColor::Yellow,
            light_centre: 1.05,
            light_corner: 0.65,
            noise: 6,
        }
    }
}

/// A rendered frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedFrame {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// YUYV bytes (`Y0 U Y1 V` per pixel pair).
    pub yuyv: Vec<u8>,
    /// When it was exposed, s.
    pub t_capture_s: f64,
}

/// The renderer: the empty field is drawn once; each frame copies it and paints the objects.
#[derive(Debug, Clone)]
pub struct Renderer {
    config: RenderConfig,
    light: Vec<f32>,
    /// Each pixel's sight line (undistorted once).
    rays: Vec<Vec3>,
    /// Where each pixel's sight line meets the plane at a height, per height drawn so far
    /// (the ball's centre, the robots' tops): worked out on first use; NaN where it misses.
    planes: Vec<(f32, Vec<Vec2>)>,
    background: Vec<u8>,
    /// Pixel noise, drawn once: each byte's offset as what to add and what to take away
    /// (saturating), twice a frame's length; each frame takes a frame's length of it from a
    /// place its own random draw picks.
    noise_add: Vec<u8>,
    noise_sub: Vec<u8>,
}

/// A colour's YUV at full light, U and V about 128: under light `k` (no channel saturating)
/// the pixel is `k` times it, about 128 — what [`to_yuv`] gives, up to rounding.
fn yuv_at_full_light(rgb: [u8; 3]) -> [f32; 3] {
    let [r, g, b] = rgb.map(f32::from);
    [0.299 * r + 0.587 * g + 0.114 * b, -0.169 * r - 0.331 * g + 0.5 * b, 0.5 * r - 0.419 * g - 0.081 * b]
}

fn to_yuv(rgb: [u8; 3], k: f32) -> (u8, u8, u8) {
    let s = |x: u8| (f32::from(x) * k).clamp(0.0, 255.0);
    let (r, g, b) = (s(rgb[0]), s(rgb[1]), s(rgb[2]));
    let y = 0.299 * r + 0.587 * g + 0.114 * b;
    let u = -0.169 * r - 0.331 * g + 0.5 * b + 128.0;
    let v = 0.5 * r - 0.419 * g - 0.081 * b + 128.0;
    (y.clamp(0.0, 255.0) as u8, u.clamp(0.0, 255.0) as u8, v.clamp(0.0, 255.0) as u8)
}

/// Writes one pixel's YUV into a YUYV buffer of width `w` (its pair shares U and V).
fn put(buf: &mut [u8], w: usize, x: usize, y: usize, (yy, u, v): (u8, u8, u8)) {
    put_noisy(buf, &Noise::NONE, w, x, y, (yy, u, v));
}

/// A frame's pixel noise: what to add to each byte and what to take away, saturating.
struct Noise<'a> {
    add: &'a [u8],
    sub: &'a [u8],
}

impl Noise<'_> {
    const NONE: Noise<'static> = Noise { add: &[], sub: &[] };

    /// Byte `i` of value `v`, noisy.
    #[inline]
    fn at(&self, i: usize, v: u8) -> u8 {
        match (self.add.get(i), self.sub.get(i)) {
            (Some(&a), Some(&s)) => v.saturating_add(a).saturating_sub(s),
            _ => v,
        }
    }
}

/// [`put`], with the frame's noise on each byte written (as if added to the whole frame after).
fn put_noisy(buf: &mut [u8], noise: &Noise<'_>, w: usize, x: usize, y: usize, (yy, u, v): (u8, u8, u8)) {
    let pair = (y * w + (x & !1)) * 2;
    let luma = pair + if x & 1 == 0 { 0 } else { 2 };
    buf[luma] = noise.at(luma, yy);
    buf[pair + 1] = noise.at(pair + 1, u);
    buf[pair + 3] = noise.at(pair + 3, v);
}

impl Renderer {
    /// A renderer for `field`.
    pub fn new(config: RenderConfig, field: &FieldGeometry) -> Self {
        let cam = config.camera;
        let (w, h) = (cam.width as usize, cam.height as usize);
        let rmax = Vec2::new(w as f32 / 2.0, h as f32 / 2.0).length();
        let light: Vec<f32> = (0..w * h)
            .map(|i| {
                let d =
                    Vec2::new((i % w) as f32 + 0.5 - w as f32 / 2.0, (i / w) as f32 + 0.5 - h as f32 / 2.0);
                let q = (d.length() / rmax).powi(2);
                config.light_centre + (config.light_corner - config.light_centre) * q
            })
            .collect();
        let rays = cam.sight_rays();
        let mut background = vec![0; w * h * 2];
        for (i, &k) in light.iter().enumerate() {
            let on_field = cam
                .on_plane(rays[i], 0.0)
                .is_some_and(|p| field.contains(p.x, p.y) || field.goal_side(p.x, p.y).is_some());
            let rgb = if on_field { CARPET_RGB } else { WHITE_RGB };
            put(&mut background, w, i % w, i / w, to_yuv(rgb, k));
        }
        // Uniform over −noise..=noise, from a random byte (its 256 values split as evenly as
        // 2·noise + 1 allow).
        let n = i32::from(config.noise);
        let mut draw = Pcg64Mcg::seed_from_u64(NOISE_SEED);
        let len = if n > 0 { 4 * w * h } else { 0 };
        let (mut noise_add, mut noise_sub) = (Vec::with_capacity(len), Vec::with_capacity(len));
        while noise_add.len() < len {
            for b in draw.next_u64().to_le_bytes() {
                let d = i32::from(b) * (2 * n + 1) / 256 - n;
                noise_add.push(d.max(0) as u8);
                noise_sub.push((-d).max(0) as u8);
            }
        }
        Self { config, light, rays, planes: Vec::new(), background, noise_add, noise_sub }
    }

    /// The configuration.
    pub fn config(&self) -> &RenderConfig {
        &self.config
    }

    /// Where every pixel's sight line meets the plane at height `h`, kept from first use.
    fn plane(&mut self, h: f32) {
        if !self.planes.iter().any(|(k, _)| k.to_bits() == h.to_bits()) {
            let cam = self.config.camera;
            let points = self.rays.iter().map(|&r| cam.on_plane(r, h).unwrap_or(Vec2::NAN)).collect();
            self.planes.push((h, points));
        }
    }

    /// Paints, with the frame's `noise`, every pixel whose sight line meets the plane at height
    /// `h` (made by [`Renderer::plane`]) inside `inside`, which spans at most `extent` (m) about
    /// `centre` along x and along y.
    #[allow(clippy::too_many_arguments)]
    fn fill(
        &self,
        buf: &mut [u8],
        noise: &Noise<'_>,
        centre: Vec2,
        extent: f32,
        h: f32,
        rgb: [u8; 3],
        inside: impl Fn(Vec2) -> bool,
    ) {
        let cam = self.config.camera;
        let Some((_, plane)) = self.planes.iter().find(|(k, _)| k.to_bits() == h.to_bits()) else { return };
        let corners = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
            .map(|(a, b)| cam.project(Vec3::new(centre.x + a * extent, centre.y + b * extent, h)));
        let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
        for c in corners {
            let Some(c) = c else { return };
            (x0, y0, x1, y1) = (x0.min(c.x), y0.min(c.y), x1.max(c.x), y1.max(c.y));
        }
        let clamp = |v: f32, hi: u32| (v.max(0.0) as u32).min(hi);
        let (x0, x1) = (clamp(x0 - 1.0, cam.width), clamp(x1 + 2.0, cam.width));
        let (y0, y1) = (clamp(y0 - 1.0, cam.height), clamp(y1 + 2.0, cam.height));
        let w = cam.width as usize;
        // Colours no channel of which saturates under the brightest light take the linear way.
        let brightest = self.config.light_centre.max(self.config.light_corner);
        let linear = rgb.iter().all(|&c| f32::from(c) * brightest <= 255.0).then(|| yuv_at_full_light(rgb));
        let shade = |k: f32| match linear {
            Some([yy, u, v]) => (
                (yy * k).clamp(0.0, 255.0) as u8,
                (u * k + 128.0).clamp(0.0, 255.0) as u8,
                (v * k + 128.0).clamp(0.0, 255.0) as u8,
            ),
            None => to_yuv(rgb, k),
        };
        // Every shape is convex (a disc, a square), and so is each row's run of it: found from
        // both ends, then painted without a test a pixel.
        for y in y0 as usize..y1 as usize {
            let hit = |x: &u32| {
                let p = plane[y * w + *x as usize];
                !p.x.is_nan() && inside(p)
            };
            let Some(first) = (x0..x1).find(hit) else { continue };
            let last = (first..x1).rev().find(hit).unwrap_or(first);
            for x in first as usize..=last as usize {
                put_noisy(buf, noise, w, x, y, shade(self.light[y * w + x]));
            }
        }
    }

    /// A frame of the ball and the robots (true states), exposed at `t_s`.
    /// Sizes come from `config` (ball radius, robot size and height).
    pub fn render(
        &mut self,
        ball: &BallState,
        robots: &[RobotState],
        config: &SimConfig,
        t_s: f64,
        rng: &mut Pcg64,
    ) -> RenderedFrame {
        let (ball_radius, robot_half_size, robot_height) =
            (config.ball.radius, config.robot.model.half_size_m, config.robot.model.height_m);
        self.plane(ball_radius);
        self.plane(robot_height);
        // The frame's noise: one draw of the renderer's own stream picks where in the noise
        // drawn once it lies. The empty field goes in with it, in one pass; each object's
        // pixels get theirs as they are painted.
        let len = self.background.len();
        let noise = if self.config.noise > 0 {
            let at = (rng.next_u64() % (self.noise_add.len() - len + 1) as u64) as usize;
            Noise { add: &self.noise_add[at..at + len], sub: &self.noise_sub[at..at + len] }
        } else {
            Noise::NONE
        };
        let mut buf: Vec<u8> = if self.config.noise > 0 {
            self.background
                .iter()
                .zip(noise.add)
                .zip(noise.sub)
                .map(|((&v, &a), &s)| v.saturating_add(a).saturating_sub(s))
                .collect()
        } else {
            self.background.clone()
        };
        let noise = &noise;
        let b = Vec2::new(ball.x, ball.y);
        let r2 = ball_radius * ball_radius;
        self.fill(&mut buf, noise, b, ball_radius, ball_radius, ColorClass::Orange.rgb(), |p| {
            (p - b).length_squared() <= r2
        });
        let p = self.config.pattern;
        for r in robots {
            let c = Vec2::new(r.x, r.y);
            let (s, co) = r.heading.sin_cos();
            let h = robot_height;
            // The rotated square's extent along x and y (the fill adds a pixel's margin).
            let extent = robot_half_size * (co.abs() + s.abs());
            self.fill(&mut buf, noise, c, extent, h, ROBOT_TOP_RGB, |q| {
                // `robot::to_body` with the heading's sine and cosine worked out once.
                let d = q - c;
                covers(&config.robot, Vector::new(co * d.x + s * d.y, -s * d.x + co * d.y))
            });
            let team = if r.team == TeamColor::Yellow { ColorClass::Yellow } else { ColorClass::Blue };
            let mr2 = p.marker_radius * p.marker_radius;
            self.fill(&mut buf, noise, c, p.marker_radius, h, team.rgb(), |q| {
                (q - c).length_squared() <= mr2
            });
            if r.team == self.config.patterned_team {
                let (left, right) = Pattern::patches(r.id);
                let pr2 = p.patch_radius * p.patch_radius;
                for (class, side) in [(left, 1.0f32), (right, -1.0)] {
                    let o = Vec2::new(p.patch_offset.x, side * p.patch_offset.y);
                    let centre = c + Vec2::new(co * o.x - s * o.y, s * o.x + co * o.y);
                    self.fill(&mut buf, noise, centre, p.patch_radius, h, class.rgb(), |q| {
                        (q - centre).length_squared() <= pr2
                    });
                }
            }
        }
        let cam = self.config.camera;
        RenderedFrame { width: cam.width, height: cam.height, yuyv: buf, t_capture_s: t_s }
    }
}
