//! Generates the textures under `assets/textures/`: `cargo run --release --example make_textures`.
//! `sky.hdr` is an environment for image-based lighting: an equirectangular HDR image (see
//! [`sky_radiance`]).
//!
//! Everything is procedural and deterministic (tileable value noise and sine waves), so the
//! images' origin is this file.

use std::f32::consts::TAU;
use std::path::Path;

use image::{Rgba, RgbaImage};

const SIZE: u32 = 256;

/// A hash of integer lattice coordinates to 0..1, wrapping every `period` cells (tileable).
fn lattice(x: i32, y: i32, period: i32, seed: u32) -> f32 {
    let (x, y) = (x.rem_euclid(period) as u32, y.rem_euclid(period) as u32);
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0xffff) as f32 / 65535.0
}

/// Smooth value noise at (u, v) in 0..1 with `cells` cells per edge; tiles over 0..1.
fn noise(u: f32, v: f32, cells: i32, seed: u32) -> f32 {
    let (x, y) = (u * cells as f32, v * cells as f32);
    let (x0, y0) = (x.floor() as i32, y.floor() as i32);
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let s = |t: f32| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (s(fx), s(fy));
    let a = lattice(x0, y0, cells, seed);
    let b = lattice(x0 + 1, y0, cells, seed);
    let c = lattice(x0, y0 + 1, cells, seed);
    let d = lattice(x0 + 1, y0 + 1, cells, seed);
    (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy
}

fn fbm(u: f32, v: f32, seed: u32) -> f32 {
    (0..5).map(|o| noise(u, v, 4 << o, seed + o) / (1 << o) as f32).sum::<f32>() / 1.9375
}

fn image(f: impl Fn(f32, f32) -> [f32; 3]) -> RgbaImage {
    RgbaImage::from_fn(SIZE, SIZE, |x, y| {
        let c = f(x as f32 / SIZE as f32, y as f32 / SIZE as f32);
        let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        Rgba([b(c[0]), b(c[1]), b(c[2]), 255])
    })
}

fn grey(f: impl Fn(f32, f32) -> f32) -> RgbaImage {
    image(|u, v| {
        let g = f(u, v);
        [g, g, g]
    })
}

/// The sky's linear radiance along direction `d` (y up): a blue gradient to a hazy horizon,
/// drifting bands of cloud, a bright patch where the sun stands (its disc left out: scenes
/// light with the sun as a punctual light), and a warm ground, darker towards the nadir.
fn sky_radiance(d: glam::Vec3, u: f32) -> [f32; 3] {
    let sun = glam::Vec3::new(-0.45, 0.55, 0.7).normalize();
    if d.y >= 0.0 {
        let up = d.y;
        let t = 1.0 - (-up * 4.0).exp();
        let zenith = glam::Vec3::new(0.10, 0.26, 0.70);
        let horizon = glam::Vec3::new(0.80, 0.84, 0.90);
        let mut c = horizon.lerp(zenith, t);
        // Clouds: value noise in longitude and elevation, thinning towards the zenith.
        let cloud = (fbm(u, up * 0.9, 11) - 0.45).max(0.0) * 2.4 * (1.0 - up).powf(0.7);
        c = c.lerp(glam::Vec3::splat(1.1), cloud.min(1.0));
        let glow = d.dot(sun).max(0.0);
        c += glam::Vec3::new(1.0, 0.85, 0.6) * (glow.powf(64.0) * 6.0 + glow.powf(8.0) * 0.4);
        c.into()
    } else {
        let down = -d.y;
        let g = 0.85 + 0.15 * fbm(u, down, 12);
        let ground = glam::Vec3::new(0.26, 0.22, 0.17) * g * (1.0 - 0.5 * down);
        // A thin haze where the ground meets the sky.
        ground.lerp(glam::Vec3::new(0.6, 0.62, 0.64), (-down * 30.0).exp() * 0.6).into()
    }
}

/// `sky.hdr`: [`sky_radiance`] in an equirectangular image, longitude along x (the centre
/// column looking down -z, as shaders/environment.wgsl reads it), the top row straight up.
fn sky_hdr(path: &Path) {
    let (w, h) = (512usize, 256usize);
    let mut pixels = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
            let (lon, lat) = ((u - 0.5) * TAU, v * std::f32::consts::PI);
            let d = glam::Vec3::new(lat.sin() * lon.sin(), lat.cos(), -lat.sin() * lon.cos());
            pixels.push(image::Rgb(sky_radiance(d, u)));
        }
    }
    let file = std::io::BufWriter::new(std::fs::File::create(path).expect("create sky.hdr"));
    image::codecs::hdr::HdrEncoder::new(file).encode(&pixels, w, h).expect("write sky.hdr");
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textures");
    std::fs::create_dir_all(&dir).expect("create assets/textures");
    let save = |name: &str, img: RgbaImage| {
        img.save(dir.join(name)).expect("write texture");
        println!("wrote assets/textures/{name}");
    };

    // Sand: warm, speckled.
    save(
        "sand.png",
        image(|u, v| {
            let n = fbm(u, v, 1);
            let speck = noise(u, v, 128, 2);
            let t = 0.75 + 0.3 * n + 0.1 * speck;
            [0.78 * t, 0.66 * t, 0.46 * t]
        }),
    );
    save("sand_specular.png", grey(|u, v| 0.2 + 0.6 * (noise(u, v, 128, 3) > 0.8) as u8 as f32));

    // Crate: planks with a frame, wood grain.
    save(
        "crate.png",
        image(|u, v| {
            let edge = u.min(v).min(1.0 - u).min(1.0 - v);
            let frame = edge < 0.09;
            let plank = ((v * 4.0).fract() - 0.5).abs() > 0.47;
            let grain = 0.85 + 0.15 * (u * 60.0 + 8.0 * fbm(u, v, 4)).sin();
            let t = if frame {
                0.55
            } else if plank {
                0.35
            } else {
                grain
            };
            [0.62 * t, 0.40 * t, 0.20 * t]
        }),
    );
    save("crate_specular.png", grey(|u, v| if u.min(v).min(1.0 - u).min(1.0 - v) < 0.09 { 0.8 } else { 0.25 }));

    // Stone: grey, mottled.
    save(
        "stone.png",
        image(|u, v| {
            let n = fbm(u, v, 7);
            let t = 0.55 + 0.45 * n;
            [0.62 * t, 0.63 * t, 0.66 * t]
        }),
    );
    save("stone_specular.png", grey(|u, v| 0.3 + 0.7 * fbm(u, v, 8)));

    // Water normal map: a height field of sines with whole frequencies (so it tiles), its
    // slope encoded as a tangent-space normal (x, y in the plane, z up) mapped to 0..1.
    let waves: [(f32, f32, f32, f32); 6] = [
        (3.0, 1.0, 0.30, 0.0),
        (-2.0, 4.0, 0.22, 1.3),
        (5.0, -3.0, 0.14, 2.1),
        (1.0, 7.0, 0.10, 4.0),
        (-8.0, 5.0, 0.06, 0.7),
        (11.0, 9.0, 0.04, 5.2),
    ];
    sky_hdr(&dir.join("sky.hdr"));
    println!("wrote assets/textures/sky.hdr");

    save(
        "water_normal.png",
        image(|u, v| {
            let (mut du, mut dv) = (0.0, 0.0);
            for (a, b, amp, phase) in waves {
                let c = (TAU * (a * u + b * v) + phase).cos() * amp * TAU;
                du += a * c;
                dv += b * c;
            }
            let n = glam::Vec3::new(-du * 0.08, -dv * 0.08, 1.0).normalize();
            [n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5]
        }),
    );
}
