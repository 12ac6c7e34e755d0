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

use crate::{BallState, FieldGeometry, RobotState, SimConfig};

/// The seed of the pixel noise drawn once per renderer (which of it a frame gets is the
/// renderer's stream's draw).
const NOISE_SEED: u64 = 0x5EED_0FC0_FFEE;

/// How many noisy empty fields a renderer draws once; a frame starts as a copy of one of
/// them, picked by its stream's draw. A copy is what makes the pixel loop fast (laying the noise
/// on each frame cost more than all the objects); each field costs a frame's memory, and
/// copying from more of them is slower (they fall out of the cache). Two frames in a row have the same noise on the empty field one time in four;
/// vision never compares frames pixel by pixel.
const NOISY_FIELDS: usize = 4;

/// The objects' pixel noise comes from a pool this long (bytes), from a place each frame's draw
/// picks: small enough to stay in the cache beside the frame. Rows repeat it every 12.8 rows'
/// length (at 640 px, rows 64 apart get the same noise at the same columns): harmless for
/// vision, which never compares pixels across rows.
const OBJECT_NOISE_BYTES: usize = 16_384;

/// The light levels each colour's shade is worked out at once, from the image's centre to its
/// corners (a level apart, the light differs by 0.04 %: a tenth of a grey level).
const LIGHT_LEVELS: usize = 1024;

/// The points an outline has: a disc is a polygon of this many corners on its circle, a square
/// this many points (its sides cut into pieces, so that lens distortion bends them). The polygon
/// lies within 0.5 % of a disc's radius inside it: 0.1 mm for the ball.
const OUTLINE_POINTS: usize = 32;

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

fn to_yuv(rgb: [u8; 3], k: f32) -> (u8, u8, u8) {
    let s = |x: u8| (f32::from(x) * k).clamp(0.0, 255.0);
    let (r, g, b) = (s(rgb[0]), s(rgb[1]), s(rgb[2]));
    let y = 0.299 * r + 0.587 * g + 0.114 * b;
    let u = -0.169 * r - 0.331 * g + 0.5 * b + 128.0;
    let v = 0.5 * r - 0.419 * g - 0.081 * b + 128.0;
    (y.clamp(0.0, 255.0) as u8, u.clamp(0.0, 255.0) as u8, v.clamp(0.0, 255.0) as u8)
}

/// The renderer: the empty field is drawn once with each of [`NOISY_FIELDS`] noises; each
/// frame copies one and paints the objects, row by row between the edges of their outlines.
#[derive(Debug, Clone)]
pub struct Renderer {
    config: RenderConfig,
    light: Light,
    /// Each colour painted so far, with its YUV at each light level.
    shades: Vec<([u8; 3], Shades)>,
    /// The empty field with each of its noises, YUYV.
    fields: Vec<Vec<u8>>,
    /// The objects' pixel noise: what to add to each byte and what to take away (saturating),
    /// [`OBJECT_NOISE_BYTES`] and a row long (zeros when the noise is off).
    noise_add: Vec<u8>,
    noise_sub: Vec<u8>,
    /// Scratch: each row's leftmost and rightmost crossing of the outline being painted, px.
    spans: Vec<(f32, f32)>,
}

/// A colour's YUV at each light level.
type Shades = Vec<(u8, u8, u8)>;

/// Uneven light: `light_centre` at the image's centre, `light_corner` at its corners,
/// quadratic in the distance from the centre between, in [`LIGHT_LEVELS`] levels.
#[derive(Debug, Clone, Copy)]
struct Light {
    centre: f32,
    corner: f32,
    /// The image's size, px.
    size: (i64, i64),
    /// A pixel's level is its squared distance from the centre (in half pixels) times this,
    /// over 2³².
    scale: u64,
}

impl Light {
    fn new(config: &RenderConfig) -> Self {
        let size = (i64::from(config.camera.width), i64::from(config.camera.height));
        let corner = (size.0 * size.0 + size.1 * size.1) as u64;
        Self {
            centre: config.light_centre,
            corner: config.light_corner,
            size,
            scale: ((LIGHT_LEVELS as u64) << 32) / corner.max(1),
        }
    }

    /// The light factor at `level`.
    fn factor(self, level: usize) -> f32 {
        self.centre + (self.corner - self.centre) * level as f32 / LIGHT_LEVELS as f32
    }

    /// The light level on row `y`, as a function of the column.
    fn row(self, y: usize) -> impl Fn(usize) -> usize {
        let dy = 2 * y as i64 + 1 - self.size.1;
        move |x| {
            let dx = 2 * x as i64 + 1 - self.size.0;
            (((dx * dx + dy * dy) as u64 * self.scale) >> 32) as usize
        }
    }

    /// `rgb`'s YUV at each level.
    fn shades(self, rgb: [u8; 3]) -> Shades {
        (0..=LIGHT_LEVELS).map(|l| to_yuv(rgb, self.factor(l))).collect()
    }
}

/// Uniform pixel noise over −`n`..=`n` levels, as what to add and what to take away, from a
/// random byte each (its 256 values split as evenly as 2·n + 1 allow).
fn noise_bytes(draw: &mut impl Rng, n: u8) -> impl Iterator<Item = (u8, u8)> + '_ {
    let n = i32::from(n);
    std::iter::repeat_with(move || draw.next_u64().to_le_bytes()).flatten().map(move |b| {
        let d = i32::from(b) * (2 * n + 1) / 256 - n;
        (d.max(0) as u8, (-d).max(0) as u8)
    })
}

/// Paints pixels `first..=last` of one YUYV row (`row`, with its `noise`: what to add to each
/// byte and what to take away) in `shade`, each pixel's YUV, with the noise on every byte
/// written. A pair's U and V are those of its right pixel when both are painted, as if painted
/// one pixel after the other.
fn paint_span(
    row: &mut [u8],
    (add, sub): (&[u8], &[u8]),
    (first, last): (usize, usize),
    shade: impl Fn(usize) -> (u8, u8, u8),
) {
    let (p0, p1) = (first / 2, last / 2);
    let bytes = 4 * p0..4 * p1 + 4;
    let pairs = row[bytes.clone()]
        .chunks_exact_mut(4)
        .zip(add[bytes.clone()].chunks_exact(4).zip(sub[bytes].chunks_exact(4)));
    for (p, (out, (add, sub))) in (p0..).zip(pairs) {
        let noisy = |i: usize, v: u8| v.saturating_add(add[i]).saturating_sub(sub[i]);
        let even = (2 * p >= first).then(|| shade(2 * p));
        let odd = (2 * p < last).then(|| shade(2 * p + 1));
        if let Some((y, _, _)) = even {
            out[0] = noisy(0, y);
        }
        if let Some((y, _, _)) = odd {
            out[2] = noisy(2, y);
        }
        if let Some((_, u, v)) = odd.or(even) {
            out[1] = noisy(1, u);
            out[3] = noisy(3, v);
        }
    }
}

/// Writes one pixel's YUV into a YUYV buffer of width `w` (its pair shares U and V).
fn put(buf: &mut [u8], w: usize, x: usize, y: usize, (yy, u, v): (u8, u8, u8)) {
    let pair = (y * w + (x & !1)) * 2;
    buf[pair + if x & 1 == 0 { 0 } else { 2 }] = yy;
    buf[pair + 1] = u;
    buf[pair + 3] = v;
}

/// A disc's outline: [`OUTLINE_POINTS`] corners on its circle.
fn disc(centre: Vec2, radius: f32) -> [Vec2; OUTLINE_POINTS] {
    std::array::from_fn(|i| {
        let a = std::f32::consts::TAU * i as f32 / OUTLINE_POINTS as f32;
        centre + radius * Vec2::from_angle(a)
    })
}

/// A square's outline (half side `half`, turned to `heading`'s sine and cosine `rot`): its
/// sides cut into [`OUTLINE_POINTS`] points in all.
fn square(centre: Vec2, half: f32, rot: Vec2) -> [Vec2; OUTLINE_POINTS] {
    const PER_SIDE: usize = OUTLINE_POINTS / 4;
    let corners = [Vec2::new(-1.0, -1.0), Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0), Vec2::new(-1.0, 1.0)];
    std::array::from_fn(|i| {
        let (side, step) = (i / PER_SIDE, (i % PER_SIDE) as f32 / PER_SIDE as f32);
        let local = half * corners[side].lerp(corners[(side + 1) % 4], step);
        centre + rot.rotate(local)
    })
}

impl Renderer {
    /// A renderer for `field`.
    pub fn new(config: RenderConfig, field: &FieldGeometry) -> Self {
        let cam = config.camera;
        let (w, h) = (cam.width as usize, cam.height as usize);
        let light = Light::new(&config);
        let rays = cam.sight_rays();
        let shades = vec![(CARPET_RGB, light.shades(CARPET_RGB)), (WHITE_RGB, light.shades(WHITE_RGB))];
        let mut background = vec![0; w * h * 2];
        for y in 0..h {
            let level = light.row(y);
            for x in 0..w {
                let on_field = cam
                    .on_plane(rays[y * w + x], 0.0)
                    .is_some_and(|p| field.contains(p.x, p.y) || field.goal_side(p.x, p.y).is_some());
                let shade = &shades[if on_field { 0 } else { 1 }].1;
                put(&mut background, w, x, y, shade[level(x)]);
            }
        }
        let mut draw = Pcg64Mcg::seed_from_u64(NOISE_SEED);
        let (fields, (noise_add, noise_sub)) = if config.noise > 0 {
            let fields = (0..NOISY_FIELDS)
                .map(|_| {
                    (background.iter().zip(noise_bytes(&mut draw, config.noise)))
                        .map(|(&v, (a, s))| v.saturating_add(a).saturating_sub(s))
                        .collect()
                })
                .collect();
            (fields, noise_bytes(&mut draw, config.noise).take(OBJECT_NOISE_BYTES + 2 * w).unzip())
        } else {
            (vec![background], (vec![0; OBJECT_NOISE_BYTES + 2 * w], vec![0; OBJECT_NOISE_BYTES + 2 * w]))
        };
        Self { config, light, shades, fields, noise_add, noise_sub, spans: Vec::new() }
    }

    /// The configuration.
    pub fn config(&self) -> &RenderConfig {
        &self.config
    }

    /// Paints, with the objects' noise from `noise_at` in the pool, every pixel whose centre
    /// lies inside `outline`, a convex shape on the plane at height `h` (m): its points are
    /// projected, each row's crossings of its edges found, and the run between painted.
    fn fill(&mut self, buf: &mut [u8], noise_at: usize, outline: &[Vec2], h: f32, rgb: [u8; 3]) {
        let cam = self.config.camera;
        let (w, rows) = (cam.width as usize, cam.height as usize);
        let project = cam.projector();
        let mut image = [Vec2::ZERO; OUTLINE_POINTS];
        for (q, p) in image.iter_mut().zip(outline) {
            let Some(v) = project(Vec3::new(p.x, p.y, h)) else { return };
            *q = v;
        }
        let image = &image[..outline.len()];
        // Rows whose pixel centres (y + 0.5) lie within the outline's height.
        let (lo, hi) = image.iter().fold((f32::MAX, f32::MIN), |(lo, hi), q| (lo.min(q.y), hi.max(q.y)));
        let row_of = |v: f32| (v - 0.5).clamp(-1.0, rows as f32);
        let (y0, y1) = (row_of(lo).ceil() as i64, row_of(hi).floor() as i64);
        if y1 < y0.max(0) || y0 >= rows as i64 {
            return;
        }
        let (y0, y1) = (y0.max(0) as usize, (y1 as usize).min(rows - 1));
        self.spans.clear();
        self.spans.resize(y1 - y0 + 1, (f32::MAX, f32::MIN));
        for (i, a) in image.iter().enumerate() {
            let b = image[(i + 1) % image.len()];
            let (top, bottom) = if a.y <= b.y { (*a, b) } else { (b, *a) };
            if top.y == bottom.y {
                continue;
            }
            let slope = (bottom.x - top.x) / (bottom.y - top.y);
            let first = (row_of(top.y).ceil() as i64).max(y0 as i64);
            let last = (row_of(bottom.y).floor() as i64).min(y1 as i64);
            for y in first..=last {
                let x = top.x + (y as f32 + 0.5 - top.y) * slope;
                let span = &mut self.spans[y as usize - y0];
                *span = (span.0.min(x), span.1.max(x));
            }
        }
        let shades = match self.shades.iter().position(|(c, _)| *c == rgb) {
            Some(i) => &self.shades[i].1,
            None => {
                self.shades.push((rgb, self.light.shades(rgb)));
                &self.shades[self.shades.len() - 1].1
            }
        };
        for (y, &(left, right)) in (y0..).zip(&self.spans) {
            // Pixels whose centres (x + 0.5) lie within the row's crossings.
            let (first, last) = ((left - 0.5).ceil().max(0.0), (right - 0.5).floor().min(w as f32 - 1.0));
            if first > last {
                continue;
            }
            let row = 2 * w * y..2 * w * (y + 1);
            let at = (noise_at + row.start) % OBJECT_NOISE_BYTES;
            let noise = (&self.noise_add[at..at + 2 * w], &self.noise_sub[at..at + 2 * w]);
            let level = self.light.row(y);
            paint_span(&mut buf[row], noise, (first as usize, last as usize), |x| shades[level(x)]);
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
        let (ball_radius, robot_half_size, h) =
            (config.ball.radius, config.robot.model.half_size_m, config.robot.model.height_m);
        // The frame's noise: one draw of the renderer's own stream picks the noisy empty field
        // it starts from and where in their pool the objects' noise begins.
        let draw = if self.config.noise > 0 { rng.next_u64() } else { 0 };
        let field = (draw % self.fields.len() as u64) as usize;
        let noise_at = ((draw / NOISY_FIELDS as u64) % OBJECT_NOISE_BYTES as u64) as usize;
        let mut buf = self.fields[field].clone();
        let ball_outline = disc(Vec2::new(ball.x, ball.y), ball_radius);
        self.fill(&mut buf, noise_at, &ball_outline, ball_radius, ColorClass::Orange.rgb());
        let p = self.config.pattern;
        for r in robots {
            let c = Vec2::new(r.x, r.y);
            let rot = Vec2::from_angle(r.heading);
            self.fill(&mut buf, noise_at, &square(c, robot_half_size, rot), h, ROBOT_TOP_RGB);
            let team = if r.team == TeamColor::Yellow { ColorClass::Yellow } else { ColorClass::Blue };
            self.fill(&mut buf, noise_at, &disc(c, p.marker_radius), h, team.rgb());
            if r.team == self.config.patterned_team {
                let (left, right) = Pattern::patches(r.id);
                for (class, side) in [(left, 1.0f32), (right, -1.0)] {
                    let centre = c + rot.rotate(Vec2::new(p.patch_offset.x, side * p.patch_offset.y));
                    self.fill(&mut buf, noise_at, &disc(centre, p.patch_radius), h, class.rgb());
                }
            }
        }
        let cam = self.config.camera;
        RenderedFrame { width: cam.width, height: cam.height, yuyv: buf, t_capture_s: t_s }
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    /// Which pixels differ in luma between a frame with `robot` and `ball` and the empty field.
    fn painted(camera: Camera, robot: RobotState, ball: BallState) -> (Vec<bool>, SimConfig) {
        let config = SimConfig::default();
        let mut r =
            Renderer::new(RenderConfig { camera, noise: 0, ..RenderConfig::default() }, &config.field);
        let mut rng = Pcg64::seed_from_u64(1);
        let away = BallState { x: 9.0, y: 9.0, vx: 0.0, vy: 0.0 };
        let empty = r.render(&away, &[], &config, 0.0, &mut rng).yuyv;
        let frame = r.render(&ball, &[robot], &config, 0.0, &mut rng).yuyv;
        (frame.chunks(2).zip(empty.chunks(2)).map(|(a, b)| a[0] != b[0]).collect(), config)
    }

    /// Every pixel whose centre sees the ball or the robot's top is painted, and none that
    /// sees neither, up to a band of 1 mm about their edges: the outlines are rasterised
    /// right, on a plain and on a tilted, distorted camera.
    #[test]
    fn the_painted_pixels_are_those_whose_sight_lines_meet_the_objects() {
        let plain = Camera::overhead_default();
        let tilted = Camera {
            k1: -0.15,
            k2: 0.03,
            rotation: [3.08, 0.04, 0.03],
            position: [0.06, -0.04, 3.1],
            ..plain
        };
        for camera in [plain, tilted] {
            for (i, heading) in [0.0f32, 0.5, 2.2, -1.0].into_iter().enumerate() {
                let robot = RobotState {
                    team: TeamColor::Blue,
                    id: 0,
                    x: -0.6 + 0.4 * i as f32,
                    y: 0.2 - 0.15 * i as f32,
                    heading,
                    vx: 0.0,
                    vy: 0.0,
                    omega: 0.0,
                };
                let ball = BallState { x: 0.5 - 0.3 * i as f32, y: -0.3 + 0.2 * i as f32, vx: 0.0, vy: 0.0 };
                let (painted, config) = painted(camera, robot, ball);
                let (hs, rb, h) =
                    (config.robot.model.half_size_m, config.ball.radius, config.robot.model.height_m);
                let (mut inside, mut outside) = (0, 0);
                for (i, &is_painted) in painted.iter().enumerate() {
                    let px = Vec2::new(
                        (i % camera.width as usize) as f32 + 0.5,
                        (i / camera.width as usize) as f32 + 0.5,
                    );
                    // How far inside each object the pixel's sight line meets its plane, m.
                    let on_ball =
                        camera.unproject(px, rb).map_or(-1.0, |p| rb - p.distance(Vec2::new(ball.x, ball.y)));
                    let on_robot = camera.unproject(px, h).map_or(-1.0, |p| {
                        let local = Vec2::from_angle(-heading).rotate(p - Vec2::new(robot.x, robot.y));
                        hs - local.x.abs().max(local.y.abs())
                    });
                    let depth = f32::max(on_ball, on_robot);
                    if depth > 1e-3 {
                        assert!(is_painted, "pixel {px} sees an object {depth} m inside its edge, unpainted");
                        inside += 1;
                    } else if depth < -1e-3 {
                        assert!(
                            !is_painted,
                            "pixel {px} sees nothing ({depth} m outside), painted; heading {heading}, camera {:?}",
                            camera.rotation
                        );
                        outside += 1;
                    }
                }
                assert!(inside > 500 && outside > 100_000, "{inside} inside, {outside} outside");
            }
        }
    }
}
