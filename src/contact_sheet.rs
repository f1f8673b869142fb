//! A contact sheet: images (every texture, mip level and layer of a dump) as labelled tiles in
//! one picture, so that a graph's textures can be seen at a glance.

use image::{imageops, Rgba, RgbaImage};

/// A tile's picture area; images are scaled to fit it, keeping their shape.
pub const TILE: (u32, u32) = (160, 90);
/// The label strip under each tile.
const LABEL: u32 = 9;
const GAP: u32 = 4;
const COLUMNS: u32 = 6;
const BACKGROUND: Rgba<u8> = Rgba([24, 24, 28, 255]);
const INK: Rgba<u8> = Rgba([230, 230, 230, 255]);

/// Where tile `i` of the sheet begins (its top-left corner).
pub fn tile_origin(i: usize) -> (u32, u32) {
    tile_origin_with(i, TILE)
}

/// [`tile_origin`] for tiles of `tile` pixels.
pub fn tile_origin_with(i: usize, tile: (u32, u32)) -> (u32, u32) {
    let (col, row) = (i as u32 % COLUMNS, i as u32 / COLUMNS);
    (GAP + col * (tile.0 + GAP), GAP + row * (tile.1 + LABEL + GAP))
}

/// The sheet: each image scaled (up with nearest texels, so small mips stay sharp; down with
/// a triangle filter) into its tile, centred, with its label beneath.
pub fn contact_sheet(tiles: &[(String, RgbaImage)]) -> RgbaImage {
    contact_sheet_with(tiles, TILE)
}

/// [`contact_sheet`] with tiles of `tile` pixels.
pub fn contact_sheet_with(tiles: &[(String, RgbaImage)], tile: (u32, u32)) -> RgbaImage {
    let cols = (tiles.len() as u32).clamp(1, COLUMNS);
    let rows = (tiles.len() as u32).div_ceil(COLUMNS).max(1);
    let mut sheet = RgbaImage::from_pixel(GAP + cols * (tile.0 + GAP), GAP + rows * (tile.1 + LABEL + GAP), BACKGROUND);
    for (i, (label, img)) in tiles.iter().enumerate() {
        let (x0, y0) = tile_origin_with(i, tile);
        let (w, h) = img.dimensions();
        if w > 0 && h > 0 {
            let s = (tile.0 as f32 / w as f32).min(tile.1 as f32 / h as f32);
            let (tw, th) = (((w as f32 * s) as u32).max(1), ((h as f32 * s) as u32).max(1));
            let filter = if s >= 1.0 { imageops::FilterType::Nearest } else { imageops::FilterType::Triangle };
            let scaled = imageops::resize(img, tw, th, filter);
            imageops::overlay(
                &mut sheet,
                &scaled,
                i64::from(x0 + (tile.0 - tw.min(tile.0)) / 2),
                i64::from(y0 + (tile.1 - th.min(tile.1)) / 2),
            );
        }
        draw_text(&mut sheet, x0, y0 + tile.1 + 2, label, tile.0);
    }
    sheet
}

/// Writes `text` in a 3x5 pixel font, cut at `max_width`.
fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, max_width: u32) {
    for (i, c) in text.chars().enumerate() {
        let cx = x + 4 * i as u32;
        if cx + 3 > x + max_width {
            break;
        }
        let rows = glyph(c);
        for (dy, row) in rows.iter().enumerate() {
            for dx in 0..3 {
                if row & (0b100 >> dx) != 0 {
                    let (px, py) = (cx + dx, y + dy as u32);
                    if px < img.width() && py < img.height() {
                        img.put_pixel(px, py, INK);
                    }
                }
            }
        }
    }
}

/// Five rows of three bits; unknown characters are a box.
fn glyph(c: char) -> [u8; 5] {
    match c.to_ascii_lowercase() {
        'a' => [0b010, 0b101, 0b111, 0b101, 0b101],
        'b' => [0b110, 0b101, 0b110, 0b101, 0b110],
        'c' => [0b011, 0b100, 0b100, 0b100, 0b011],
        'd' => [0b110, 0b101, 0b101, 0b101, 0b110],
        'e' => [0b111, 0b100, 0b110, 0b100, 0b111],
        'f' => [0b111, 0b100, 0b110, 0b100, 0b100],
        'g' => [0b011, 0b100, 0b101, 0b101, 0b011],
        'h' => [0b101, 0b101, 0b111, 0b101, 0b101],
        'i' => [0b111, 0b010, 0b010, 0b010, 0b111],
        'j' => [0b001, 0b001, 0b001, 0b101, 0b010],
        'k' => [0b101, 0b101, 0b110, 0b101, 0b101],
        'l' => [0b100, 0b100, 0b100, 0b100, 0b111],
        'm' => [0b101, 0b111, 0b111, 0b101, 0b101],
        'n' => [0b110, 0b101, 0b101, 0b101, 0b101],
        'o' => [0b010, 0b101, 0b101, 0b101, 0b010],
        'p' => [0b110, 0b101, 0b110, 0b100, 0b100],
        'q' => [0b010, 0b101, 0b101, 0b110, 0b011],
        'r' => [0b110, 0b101, 0b110, 0b101, 0b101],
        's' => [0b011, 0b100, 0b010, 0b001, 0b110],
        't' => [0b111, 0b010, 0b010, 0b010, 0b010],
        'u' => [0b101, 0b101, 0b101, 0b101, 0b111],
        'v' => [0b101, 0b101, 0b101, 0b101, 0b010],
        'w' => [0b101, 0b101, 0b111, 0b111, 0b101],
        'x' => [0b101, 0b101, 0b010, 0b101, 0b101],
        'y' => [0b101, 0b101, 0b010, 0b010, 0b010],
        'z' => [0b111, 0b001, 0b010, 0b100, 0b111],
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b110, 0b001, 0b010, 0b100, 0b111],
        '3' => [0b110, 0b001, 0b010, 0b001, 0b110],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b110, 0b001, 0b110],
        '6' => [0b011, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b010, 0b010, 0b010],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b110],
        '_' => [0, 0, 0, 0, 0b111],
        '.' => [0, 0, 0, 0, 0b010],
        '-' => [0, 0, 0b111, 0, 0],
        ' ' => [0; 5],
        _ => [0b111, 0b101, 0b101, 0b101, 0b111],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_image_lands_in_its_tile_scaled_to_fit_with_its_label() {
        let red = RgbaImage::from_pixel(32, 18, Rgba([255, 0, 0, 255]));
        let blue = RgbaImage::from_pixel(2, 2, Rgba([0, 0, 255, 255]));
        let tiles: Vec<(String, RgbaImage)> =
            (0..8).map(|i| (format!("t{i}"), if i == 7 { blue.clone() } else { red.clone() })).collect();
        let sheet = contact_sheet(&tiles);
        assert_eq!(sheet.width(), GAP + 6 * (TILE.0 + GAP));
        assert_eq!(sheet.height(), GAP + 2 * (TILE.1 + LABEL + GAP));
        // A 16:9 image fills its whole tile; a square one its middle, the sides background.
        let (x, y) = tile_origin(3);
        assert_eq!(sheet.get_pixel(x + 1, y + 1).0, [255, 0, 0, 255]);
        assert_eq!(sheet.get_pixel(x + TILE.0 - 2, y + TILE.1 - 2).0, [255, 0, 0, 255]);
        let (x, y) = tile_origin(7);
        assert_eq!(sheet.get_pixel(x + TILE.0 / 2, y + TILE.1 / 2).0, [0, 0, 255, 255]);
        assert_eq!(sheet.get_pixel(x + 2, y + TILE.1 / 2), &BACKGROUND);
        // The label strip has ink, and only under tiles that exist.
        let ink = |i: usize| {
            let (x, y) = tile_origin(i);
            (x..x + 20)
                .flat_map(|px| (y + TILE.1..y + TILE.1 + LABEL).map(move |py| (px, py)))
                .any(|(px, py)| sheet.get_pixel(px, py) == &INK)
        };
        assert!(ink(0) && ink(7));
        assert!(!ink(8), "no tile 8, no label");
    }
}
