//! glTF 2.0 files (`.gltf` with external or `data:` buffers and images, `.glb`) into the scene
//! model: meshes with named attributes, materials with metallic-roughness factors and
//! textures, the node hierarchy's transforms, cameras and `KHR_lights_punctual` lights.
//!
//! The `gltf` crate parses and validates the JSON (indices, required extensions); buffers,
//! images and accessor data are read here with every range checked, since a broken file must
//! give a located error and never a panic.

mod accessors;
mod animation;
mod extensions;
mod json_path;
mod material;
mod mesh;
mod nodes;
mod skin;
mod uri;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Mat4;

use crate::diag::{Code, Diagnostic, Diagnostics, Source};
use crate::scene::animation::Rig;
use crate::scene::{Camera, Light, Material, MeshData};
use crate::source::{memo_key, Memo};

pub use json_path::locate;

/// A problem at a JSON path of the file.
#[derive(Clone, Debug)]
pub struct Fault {
    code: Code,
    path: String,
    message: String,
}

impl Fault {
    fn new(code: Code, path: &str, message: impl Into<String>) -> Fault {
        Fault { code, path: path.to_owned(), message: message.into() }
    }
}

/// An instance of one mesh primitive, at its node's world transform.
#[derive(Clone, Debug)]
pub struct ModelObject {
    /// `node/primitive`, from the node's name or index.
    pub name: String,
    /// Index into [`Model::meshes`].
    pub mesh: usize,
    /// Index into [`Model::materials`].
    pub material: usize,
    /// Model to world (the node's world matrix).
    pub world: Mat4,
    /// Its node in [`Model::rig`], where it or an ancestor is animated.
    pub node: Option<usize>,
    /// The glTF node it came from.
    pub source: usize,
}

/// What a glTF file holds, in the scene model's types.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// One mesh per primitive of each glTF mesh.
    pub meshes: Vec<MeshData>,
    /// The file's materials, then a default one (glTF's defaults) for primitives without.
    pub materials: Vec<Material>,
    /// Every primitive of every node of the default scene.
    pub objects: Vec<ModelObject>,
    /// Lights, in world space.
    pub lights: Vec<Light>,
    /// Perspective cameras, in world space.
    pub cameras: Vec<Camera>,
    /// Decoded images by the key material textures name them with (`file#images[3]`).
    pub images: Vec<(PathBuf, Arc<image::DynamicImage>)>,
    /// Other files it reads (external buffers and images), for the reload watcher.
    pub files: Vec<PathBuf>,
    /// Every node with its animation channels, where the file has animations.
    pub rig: Rig,
    /// Per camera: its node in `rig`, where it moves.
    pub camera_nodes: Vec<Option<usize>>,
    /// Per light: its node in `rig`, where it moves.
    pub light_nodes: Vec<Option<usize>>,
    /// Warnings: animation channels skipped.
    pub warnings: Diagnostics,
    /// Objects whose meshes deform every frame (animated skins and morph weights), their
    /// joints as nodes of `rig`.
    pub deformers: Vec<crate::scene::deform::Deformer>,
    /// Skinned objects: object, skin, and the primitive's JSON path.
    pub skinned: Vec<(usize, usize, String)>,
}

/// Loads a `.gltf` or `.glb` file.
pub fn load_model(path: &Path) -> Result<Model, Diagnostics> {
    let bytes = crate::source::read(path).map_err(|e| {
        Diagnostics(vec![Diagnostic::file(Code::MissingFile, path, format!("cannot read `{}`: {e}", path.display()))])
    })?;
    load_model_bytes(path, &bytes)
}

/// [`load_model`] for bytes in memory; `path` names it in messages and resolves its
/// external files.
pub fn load_model_bytes(path: &Path, bytes: &[u8]) -> Result<Model, Diagnostics> {
    // Decoding images and making tangents are most of a load: a file is decoded once per
    // process while its bytes and those of every file it names stay the same.
    static MADE: Memo<(Vec<u64>, Model)> = Memo::new(16);
    let key = memo_key((path, bytes));
    let externals =
        |files: &[PathBuf]| -> Vec<u64> { files.iter().map(|f| memo_key(crate::source::read(f).ok())).collect() };
    if let Some(made) = MADE.get(key) {
        if externals(&made.1.files) == made.0 {
            return Ok(made.1.clone());
        }
    }
    let model = decode_model(path, bytes)?;
    Ok(MADE.put(key, (externals(&model.files), model)).1.clone())
}

fn decode_model(path: &Path, bytes: &[u8]) -> Result<Model, Diagnostics> {
    let (json, blob) = split(path, bytes)?;
    let source = Source::new(path, String::from_utf8_lossy(json).into_owned());
    let glb = json.len() != bytes.len();
    let located = |f: Fault| located(&source, glb, f);
    let (doc, raw) = parse(&source, glb, json)?;
    let mut files = Vec::new();
    let buffers = uri::buffers(&doc, path, blob, &mut files).map_err(|f| Diagnostics(vec![located(f)]))?;
    let images = uri::images(&doc, path, &buffers, &mut files).map_err(|f| Diagnostics(vec![located(f)]))?;
    let mut model = Model { files, ..Default::default() };
    model.materials = material::materials(&doc, &raw, path);
    let mut skipped = Vec::new();
    let meshes = mesh::meshes(&doc, &buffers, &mut skipped).map_err(|f| Diagnostics(vec![located(f)]))?;
    let mut layout = Vec::with_capacity(meshes.len());
    for prims in meshes {
        let first = model.meshes.len();
        let mut materials = Vec::with_capacity(prims.len());
        for mut p in prims {
            p.mesh.undrawn_warning = p.undrawn.map(located);
            model.meshes.push(p.mesh);
            materials.push(p.material);
        }
        layout.push((first, materials));
    }
    nodes::instantiate(&doc, &layout, &mut model).map_err(|f| Diagnostics(vec![located(f)]))?;
    let skins = skin::skins(&doc, &buffers).map_err(|f| Diagnostics(vec![located(f)]))?;
    match animation::rig(&doc, &buffers, &mut skipped).map_err(|f| Diagnostics(vec![located(f)]))? {
        // Only what moves follows its node; the rest keeps its world matrix.
        Some((rig, moving, weights)) => {
            let keep = |n: &mut Option<usize>| *n = n.filter(|&n| moving[n]);
            model.objects.iter_mut().for_each(|o| keep(&mut o.node));
            model.camera_nodes.iter_mut().for_each(keep);
            model.light_nodes.iter_mut().for_each(keep);
            model.rig = rig;
            skin::deformers(&doc, &mut model, &skins, Some(&moving), weights)
                .map_err(|f| Diagnostics(vec![located(f)]))?;
        }
        None => {
            model.objects.iter_mut().for_each(|o| o.node = None);
            model.camera_nodes.iter_mut().for_each(|n| *n = None);
            model.light_nodes.iter_mut().for_each(|n| *n = None);
            skin::deformers(&doc, &mut model, &skins, None, Vec::new()).map_err(|f| Diagnostics(vec![located(f)]))?;
        }
    }
    model.warnings = Diagnostics(skipped.into_iter().map(located).collect());
    model.images = images.into_iter().enumerate().map(|(i, img)| (material::image_key(path, i), img)).collect();
    Ok(model)
}

/// The JSON text and, for `.glb`, the binary chunk.
fn split<'a>(path: &Path, bytes: &'a [u8]) -> Result<(&'a [u8], Option<Vec<u8>>), Diagnostics> {
    if !bytes.starts_with(b"glTF") {
        return Ok((bytes, None));
    }
    let fail = |msg: String| Diagnostics(vec![Diagnostic::file(Code::GltfSyntax, path, msg)]);
    let word = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(fail("the binary glTF header is cut short".into()));
    };
    if version != 2 {
        return Err(fail(format!("binary glTF version {version}; only version 2 is supported")));
    }
    if length > bytes.len() || length < 12 {
        return Err(fail(format!(
            "the binary glTF is truncated: its header says {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    match gltf::Glb::from_slice(&bytes[..length]) {
        Ok(glb) => {
            let json_len = glb.json.len();
            // The JSON chunk starts after the 12-byte header and its own 8-byte header.
            Ok((&bytes[20..20 + json_len], glb.bin.map(|b| b.into_owned())))
        }
        Err(e) => Err(fail(format!("not a valid binary glTF: {e}"))),
    }
}

/// The document, validated, and its JSON as a value (for what the crate does not read).
/// Unsupported required extensions come first: they are why the file cannot be drawn, and a
/// file that needs one (Draco) may break other rules only through it.
fn parse(source: &Source, glb: bool, json: &[u8]) -> Result<(gltf::Document, serde_json::Value), Diagnostics> {
    match gltf::Gltf::from_slice_without_validation(json) {
        Err(gltf::Error::Deserialize(e)) => {
            let loc = crate::diag::Location { line: e.line(), col: e.column().max(1), len: 1 };
            let msg = strip_position(&e.to_string());
            let d = Diagnostic::at(Code::GltfSyntax, source, loc, format!("glTF JSON: {msg}"));
            Err(Diagnostics(vec![if glb { d.with_note("in the file's JSON chunk") } else { d }]))
        }
        Err(e) => Err(Diagnostics(vec![Diagnostic::file(Code::GltfSyntax, &source.path, format!("not glTF: {e}"))])),
        Ok(g) => {
            use gltf::json::validation::Validate;
            let raw: serde_json::Value = serde_json::from_slice(json).unwrap_or_default();
            let mut faults = extensions::unsupported_required(&raw);
            let root = g.document.as_json();
            // The crate's validation indexes `accessors` with each POSITION unchecked.
            for (m, mesh) in root.meshes.iter().enumerate() {
                for (p, prim) in mesh.primitives.iter().enumerate() {
                    let pos = prim.attributes.get(&gltf::json::validation::Checked::Valid(gltf::Semantic::Positions));
                    if pos.is_some_and(|a| a.value() >= root.accessors.len()) {
                        let at = format!("meshes[{m}].primitives[{p}].attributes.POSITION");
                        faults.push(Fault::new(Code::GltfInvalid, &at, "an index that is out of range"));
                        return Err(Diagnostics(faults.into_iter().map(|f| located(source, glb, f)).collect()));
                    }
                }
            }
            let mut errors = Vec::new();
            root.validate(root, gltf::json::Path::new, &mut |path, error| errors.push((path(), error)));
            faults.extend(errors.into_iter().filter_map(|(p, e)| validation(&p.0, e)));
            if faults.is_empty() {
                return Ok((g.document, raw));
            }
            Err(Diagnostics(faults.into_iter().take(16).map(|f| located(source, glb, f)).collect()))
        }
    }
}

/// serde_json ends its messages with "at line L column C", which the location already says.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_owned(),
        None => msg.to_owned(),
    }
}

/// The crate's finding as a fault, or `None` where it is not one: required extensions are
/// judged by [`extensions::unsupported_required`] (the crate's list is its own), and fields
/// the crate calls missing that glTF 2.0 makes optional are no errors.
fn validation(path: &str, e: gltf::json::validation::Error) -> Option<Fault> {
    use gltf::json::validation::Error as E;
    // `extensionsRequired[0] = "KHR_x"`: the path and the name in one string.
    if path.contains(" = ") {
        return None;
    }
    let path = dotted(path);
    if e == E::Missing && optional_in_gltf(&path) {
        return None;
    }
    let (code, what) = match e {
        E::IndexOutOfBounds => (Code::GltfInvalid, "an index that is out of range"),
        E::Invalid => (Code::GltfInvalid, "an invalid value"),
        E::Missing => (Code::GltfInvalid, "a required value is missing"),
        E::Oversize => (Code::GltfInvalid, "a size beyond what this machine can address"),
        E::Unsupported => (Code::GltfUnsupported, "something tidegraph does not support"),
    };
    Some(Fault::new(code, &path, what))
}

/// Fields the `gltf` crate reports missing though the glTF 2.0 schema makes them optional:
/// an accessor's `bufferView` (without one it is zeros, or its sparse values over zeros), a
/// texture's `source` (an extension may give one; without, the slot is untextured), a
/// primitive's `POSITION` (the primitive is skipped, with a warning) and its `min` and `max`
/// (the spec asks for them, the schema does not; bounds are computed from the data).
fn optional_in_gltf(path: &str) -> bool {
    let last = path.rsplit('.').next().unwrap_or("");
    let parent = path.rsplit('.').nth(1).unwrap_or("");
    match last {
        "bufferView" => path.starts_with("accessors["),
        "source" => path.starts_with("textures["),
        "POSITION" => parent == "attributes",
        "min" | "max" => parent == "POSITION",
        _ => false,
    }
}

/// `attributes["NORMAL"]` as `attributes.NORMAL`, the way the path is written in messages.
fn dotted(path: &str) -> String {
    path.replace("[\"", ".").replace("\"]", "")
}

fn located(source: &Source, glb: bool, f: Fault) -> Diagnostic {
    let (at, len) = locate(&source.text, &f.path);
    let d = Diagnostic::at(f.code, source, source.locate(at, len), f.message);
    let d = if glb { d.with_note("in the file's JSON chunk") } else { d };
    d.with_note(format!("at `{}`", dotted(&f.path)))
}
