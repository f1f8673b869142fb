//! Decoded image files as the texel bytes of a texture format: an `Image` texture may be
//! declared in any colour format, and its file is converted to it on upload.
//!
//! Channels map in order (R8 keeps red, Rg8 red and green, BGRA swizzles), 8-bit formats keep
//! the file's 8-bit values as they are (so an sRGB format reads them as sRGB-encoded), and
//! float formats get the file's values in 0..1, at the file's own precision (16-bit PNGs keep
//! their 16 bits), not decoded from sRGB: an image used as data (a normal map, a height map)
//! keeps its numbers. Rgb10a2Unorm gets the file's values at 10 (and 2) bits. Integer
//! formats and Rg11b10Ufloat hold no images: an image texture declared in one is refused when
//! the graph is validated.

use crate::desc::Format;

/// The texel bytes of `img` in `format`, rows packed, or `None` where the format cannot hold
/// an image (see [`Format::holds_images`]).
pub fn image_texels(img: &image::DynamicImage, format: Format) -> Option<Vec<u8>> {
    use Format as F;
    let eight = || img.to_rgba8().into_raw();
    let float = || img.to_rgba32f().into_raw();
    let pick = |bytes: Vec<u8>, channels: &[usize]| -> Vec<u8> {
        bytes.chunks_exact(4).flat_map(|px| channels.iter().map(move |&c| px[c])).collect()
    };
    let halves = |values: Vec<f32>, channels: usize| -> Vec<u8> {
        values
            .chunks_exact(4)
            .flat_map(|px| px[..channels].iter().flat_map(|&v| half::f16::from_f32(v).to_le_bytes()))
            .collect()
    };
    let floats = |values: Vec<f32>, channels: &[usize]| -> Vec<u8> {
        values.chunks_exact(4).flat_map(|px| channels.iter().flat_map(move |&c| px[c].to_le_bytes())).collect()
    };
    Some(match format {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => eight(),
        F::Bgra8Unorm | F::Bgra8UnormSrgb => pick(eight(), &[2, 1, 0, 3]),
        F::R8Unorm => pick(eight(), &[0]),
        F::Rg8Unorm => pick(eight(), &[0, 1]),
        F::R16Float => halves(float(), 1),
        F::Rg16Float => halves(float(), 2),
        F::Rgba16Float => halves(float(), 4),
        F::R32Float => floats(float(), &[0]),
        F::Rgba32Float => floats(float(), &[0, 1, 2, 3]),
        // 10 bits for red, green and blue and 2 for alpha, red in the low bits.
        F::Rgb10a2Unorm => float()
            .chunks_exact(4)
            .flat_map(|px| {
                let q = |v: f32, bits: u32| (v.clamp(0.0, 1.0) * ((1 << bits) - 1) as f32).round() as u32;
                (q(px[0], 10) | q(px[1], 10) << 10 | q(px[2], 10) << 20 | q(px[3], 2) << 30).to_le_bytes()
            })
            .collect(),
        F::R32Uint
        | F::Rg32Uint
        | F::Rgba32Uint
        | F::R32Sint
        | F::Rgba16Uint
        | F::Rg11b10Ufloat
        | F::Depth16Unorm
        | F::Depth24Plus
        | F::Depth32Float
        | F::Depth24PlusStencil8 => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_pixel(rgba: [u8; 4]) -> image::DynamicImage {
        image::DynamicImage::ImageRgba8(image::RgbaImage::from_pixel(1, 1, image::Rgba(rgba)))
    }

    #[test]
    fn every_colour_format_gets_exactly_its_texel_size() {
        let img = image::DynamicImage::ImageRgba8(image::RgbaImage::from_pixel(3, 2, image::Rgba([1, 2, 3, 4])));
        for f in [
            Format::R8Unorm,
            Format::Rg8Unorm,
            Format::Rgba8Unorm,
            Format::Rgba8UnormSrgb,
            Format::Bgra8Unorm,
            Format::Bgra8UnormSrgb,
            Format::R16Float,
            Format::Rg16Float,
            Format::Rgba16Float,
            Format::R32Float,
            Format::Rgba32Float,
            Format::Rgb10a2Unorm,
        ] {
            let bytes = image_texels(&img, f).unwrap();
            assert_eq!(bytes.len() as u64, 6 * f.bytes_per_texel(), "{f:?}");
            assert!(f.holds_images());
        }
        for f in [
            Format::Depth16Unorm,
            Format::Depth24Plus,
            Format::Depth32Float,
            Format::Depth24PlusStencil8,
            Format::R32Uint,
            Format::Rg32Uint,
            Format::Rgba32Uint,
            Format::R32Sint,
            Format::Rgba16Uint,
            Format::Rg11b10Ufloat,
        ] {
            assert!(image_texels(&img, f).is_none() && !f.holds_images());
        }
    }

    #[test]
    fn channels_map_in_order_and_floats_keep_the_file_values() {
        let img = one_pixel([255, 128, 0, 64]);
        assert_eq!(image_texels(&img, Format::R8Unorm).unwrap(), [255]);
        assert_eq!(image_texels(&img, Format::Rg8Unorm).unwrap(), [255, 128]);
        assert_eq!(image_texels(&img, Format::Bgra8Unorm).unwrap(), [0, 128, 255, 64]);
        let f = image_texels(&img, Format::Rgba32Float).unwrap();
        let v: Vec<f32> = f.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        assert_eq!(v, [1.0, 128.0 / 255.0, 0.0, 64.0 / 255.0]);
        let h = image_texels(&img, Format::Rg16Float).unwrap();
        let v: Vec<f32> = h.chunks_exact(2).map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32()).collect();
        assert_eq!(v[0], 1.0);
        assert!((v[1] - 128.0 / 255.0).abs() < 1e-3);
        // 1023, 514 (128/255 of 1023, rounded), 0, 1 (64/255 of 3, rounded).
        let p = u32::from_le_bytes(image_texels(&img, Format::Rgb10a2Unorm).unwrap().try_into().unwrap());
        assert_eq!((p & 1023, p >> 10 & 1023, p >> 20 & 1023, p >> 30), (1023, 514, 0, 1));
    }
}
