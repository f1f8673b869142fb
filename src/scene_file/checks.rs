//! The checks of a scene file before it is built: names unique and known, shapes that can
//! be made, files that exist, values in range.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use crate::desc::{SceneDesc, Shape};
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::layouts::MAX_LIGHTS;
use crate::load::{resolve, Parsed};
use crate::names::did_you_mean;

/// Largest grid resolution or sphere segment count accepted (keeps meshes reasonable).
const MAX_RESOLUTION: u32 = 1024;

/// Every mesh's shape has positive sizes and counts within [`MAX_RESOLUTION`].
pub(super) fn check_meshes(parsed: &Parsed<SceneDesc>, diags: &mut Diagnostics) {
    for (i, m) in parsed.value.meshes.iter().enumerate() {
        let at = format!("meshes[{i}].shape");
        let bad = match m.shape {
            Shape::Plane { size, subdivisions } => {
                !positive(size) || subdivisions == 0 || subdivisions > MAX_RESOLUTION
            }
            Shape::Cube { size } => !positive(size),
            Shape::Sphere { radius, segments, rings } => {
                !positive(radius) || segments < 3 || rings < 2 || segments > MAX_RESOLUTION || rings > MAX_RESOLUTION
            }
            Shape::Heightfield { size, resolution, depth, flat_radius, .. } => {
                !positive(size)
                    || resolution == 0
                    || resolution > MAX_RESOLUTION
                    || !depth.is_finite()
                    || !(0.0..1.0).contains(&flat_radius)
            }
        };
        if bad {
            diags.push(parsed.error(
            Code::BadValue,
            &at,
            format!("mesh `{}` has an impossible shape: sizes must be > 0, counts between 1 (3 for sphere segments) and {MAX_RESOLUTION}, flat_radius in 0..1", m.name),
        ));
        }
    }
}

/// Every texture file a material names exists.
pub(super) fn check_material_files(parsed: &Parsed<SceneDesc>, path: &Path, diags: &mut Diagnostics) {
    for (i, m) in parsed.value.materials.iter().enumerate() {
        for (slot, file) in &m.textures {
            let p = resolve(path, file);
            if !crate::source::is_file(&p) {
                diags.push(parsed.error(
                    Code::MissingFile,
                    &format!("materials[{i}].textures.{slot}"),
                    format!("texture `{}` of material `{}` does not exist", p.display(), m.name),
                ));
            }
        }
    }
}

/// Every object names a known mesh and material, and has a scale that keeps it solid.
pub(super) fn check_objects(
    parsed: &Parsed<SceneDesc>,
    meshes: &HashMap<&str, usize>,
    materials: &HashMap<&str, usize>,
    diags: &mut Diagnostics,
) {
    for (i, o) in parsed.value.objects.iter().enumerate() {
        if !meshes.contains_key(o.mesh.as_str()) {
            diags.push(unknown(parsed, &format!("objects[{i}].mesh"), "mesh", &o.mesh, meshes.keys().copied()));
        }
        if !materials.contains_key(o.material.as_str()) {
            diags.push(unknown(
                parsed,
                &format!("objects[{i}].material"),
                "material",
                &o.material,
                materials.keys().copied(),
            ));
        }
        if o.scale.iter().any(|s| *s == 0.0 || !s.is_finite()) {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("objects[{i}].scale"),
                "a scale of zero (or not finite) flattens the object",
            ));
        }
    }
}

/// At most [`MAX_LIGHTS`] lights, and at least one camera, each of them valid.
pub(super) fn check_lights_and_cameras(parsed: &Parsed<SceneDesc>, diags: &mut Diagnostics) {
    let desc = &parsed.value;
    if desc.lights.len() > MAX_LIGHTS {
        diags.push(parsed.error(
            Code::BadValue,
            &format!("lights[{MAX_LIGHTS}]"),
            format!("at most {MAX_LIGHTS} lights; this scene has {}", desc.lights.len()),
        ));
    }
    if desc.cameras.is_empty() {
        diags.push(parsed.error(Code::BadValue, "cameras", "a scene needs at least one camera"));
    }
    for (i, c) in desc.cameras.iter().enumerate() {
        super::cameras::check(parsed, i, c, diags);
    }
}

/// Every plane has a normal to stand on.
pub(super) fn check_planes(parsed: &Parsed<SceneDesc>, diags: &mut Diagnostics) {
    for (i, p) in parsed.value.planes.iter().enumerate() {
        if Vec3::from(p.normal).length() < 1e-6 {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("planes[{i}].normal"),
                format!("plane `{}` has a zero normal", p.name),
            ));
        }
    }
}

/// `x > 0`, false for NaN.
fn positive(x: f32) -> bool {
    x > 0.0
}

/// Indices by name; reports duplicates at the second occurrence.
pub(super) fn unique<'a, T>(
    parsed: &Parsed<T>,
    diags: &mut Diagnostics,
    list: &str,
    names: impl Iterator<Item = &'a str>,
) -> HashMap<&'a str, usize> {
    let mut map = HashMap::new();
    for (i, name) in names.enumerate() {
        if map.insert(name, i).is_some() {
            diags.push(parsed.error(
                Code::DuplicateName,
                &format!("{list}[{i}].name"),
                format!("`{name}` is defined twice in `{list}`"),
            ));
        }
    }
    map
}

fn unknown<'a, T>(
    parsed: &Parsed<T>,
    at: &str,
    what: &str,
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Diagnostic {
    let d = parsed.error(Code::UnknownName, at, format!("unknown {what} `{name}`"));
    match did_you_mean(name, candidates) {
        Some(best) => d.with_help(format!("did you mean `{best}`?")),
        None => d,
    }
}
