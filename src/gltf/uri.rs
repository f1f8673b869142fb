//! Buffers and images: `data:` URIs, files relative to the glTF file, the `.glb` binary chunk,
//! and images in buffer views, each checked before it is read.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::Fault;
use crate::diag::Code;

/// Images larger than this on a side are refused before decoding.
const MAX_IMAGE_SIDE: u32 = 16384;

/// Every buffer's bytes, at least as long as the file declares.
pub fn buffers(
    doc: &gltf::Document,
    path: &Path,
    mut blob: Option<Vec<u8>>,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<Vec<u8>>, Fault> {
    let mut out = Vec::new();
    for (i, b) in doc.as_json().buffers.iter().enumerate() {
        let at = format!("buffers[{i}]");
        let data = match &b.uri {
            Some(uri) => read_uri(path, uri, &format!("{at}.uri"), files)?,
            None => blob.take().ok_or_else(|| {
                Fault::new(
                    Code::GltfInvalid,
                    &at,
                    "a buffer without `uri` needs a .glb binary chunk, and there is none",
                )
            })?,
        };
        let declared = b.byte_length.0 as usize;
        if data.len() < declared {
            return Err(Fault::new(
                Code::GltfShortBuffer,
                &format!("{at}.byteLength"),
                format!("buffer {i} declares {declared} bytes but holds {}", data.len()),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Every image, decoded (PNG or JPEG).
pub fn images(
    doc: &gltf::Document,
    path: &Path,
    buffers: &[Vec<u8>],
    files: &mut Vec<PathBuf>,
) -> Result<Vec<Arc<image::DynamicImage>>, Fault> {
    let mut out = Vec::new();
    for (i, img) in doc.as_json().images.iter().enumerate() {
        let at = format!("images[{i}]");
        let bytes = match (&img.uri, &img.buffer_view) {
            (Some(uri), _) => read_uri(path, uri, &format!("{at}.uri"), files)?,
            (None, Some(view)) => {
                let v = doc
                    .views()
                    .nth(view.value())
                    .ok_or_else(|| Fault::new(Code::GltfInvalid, &format!("{at}.bufferView"), "no such buffer view"))?;
                let data = &buffers[v.buffer().index()];
                let end = v.offset().checked_add(v.length()).filter(|&e| e <= data.len()).ok_or_else(|| {
                    Fault::new(
                        Code::GltfShortBuffer,
                        &format!("bufferViews[{}]", v.index()),
                        format!("buffer view {} of image {i} runs past its buffer's {} bytes", v.index(), data.len()),
                    )
                })?;
                data[v.offset()..end].to_vec()
            }
            (None, None) => return Err(Fault::new(Code::GltfInvalid, &at, "an image needs a `uri` or a `bufferView`")),
        };
        out.push(Arc::new(decode(&bytes, &at)?));
    }
    Ok(out)
}

fn decode(bytes: &[u8], at: &str) -> Result<image::DynamicImage, Fault> {
    let bad = |msg: String| Fault::new(Code::GltfImage, at, msg);
    let format = image::guess_format(bytes).map_err(|_| bad("the image is neither PNG nor JPEG".into()))?;
    if !matches!(format, image::ImageFormat::Png | image::ImageFormat::Jpeg) {
        return Err(bad(format!("{format:?} images are not supported; glTF images are PNG or JPEG")));
    }
    let reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), format);
    let mut decoder = reader.into_decoder().map_err(|e| bad(format!("the image cannot be decoded: {e}")))?;
    let (w, h) = image::ImageDecoder::dimensions(&decoder);
    if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(bad(format!("the image is {w}x{h}; sides from 1 to {MAX_IMAGE_SIDE} are supported")));
    }
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(1 << 31);
    let _ = image::ImageDecoder::set_limits(&mut decoder, limits);
    image::DynamicImage::from_decoder(decoder).map_err(|e| bad(format!("the image cannot be decoded: {e}")))
}

/// A URI's bytes: `data:` (base64), or a file relative to the glTF file.
fn read_uri(path: &Path, uri: &str, at: &str, files: &mut Vec<PathBuf>) -> Result<Vec<u8>, Fault> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((_, data)) = rest.split_once(";base64,") else {
            return Err(Fault::new(Code::GltfInvalid, at, "only base64 `data:` URIs are supported"));
        };
        return base64::decode(data.trim())
            .map_err(|e| Fault::new(Code::GltfInvalid, at, format!("the `data:` URI is not valid base64: {e}")));
    }
    if uri.contains("://") && !uri.starts_with("file://") {
        return Err(Fault::new(Code::GltfUnsupported, at, format!("`{uri}`: only files and `data:` URIs are read")));
    }
    let rel = uri.strip_prefix("file://").unwrap_or(uri);
    let decoded = percent_decode(rel)
        .ok_or_else(|| Fault::new(Code::GltfInvalid, at, "the URI is not valid percent-encoded UTF-8"))?;
    let file = crate::load::resolve(path, &decoded);
    let bytes = crate::source::read(&file)
        .map_err(|e| Fault::new(Code::MissingFile, at, format!("cannot read `{}`: {e}", file.display())))?;
    files.push(file);
    Ok(bytes)
}

/// `%20` and friends; `None` for a bad escape or bytes that are not UTF-8.
fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}
