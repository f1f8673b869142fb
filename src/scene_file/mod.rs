//! Scene files to a [`Scene`], with every mistake located: RON scenes (checked in
//! `checks.rs`, their cameras in `cameras.rs`, their animations in `keys.rs`), the glTF models
//! they place, and glTF files as scenes of their own.

mod cameras;
mod checks;
mod keys;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use glam::{EulerRot, Mat4, Quat, Vec3};

use crate::desc::{LightDesc, MaterialDesc, ModelDesc, ObjectDesc, SceneDesc};
use crate::diag::{Code, Diagnostics, Source};
use crate::gltf::Model;
use crate::layouts::MAX_LIGHTS;
use crate::load::{parse_str, read_source, resolve, Parsed};
use crate::scene::{world_bounds, Camera, Light, Material, MeshData, Object, Pbr, Plane, Scene, TextureInfo};
use checks::{check_lights_and_cameras, check_material_files, check_meshes, check_objects, check_planes, unique};

/// Loads and checks a scene file: RON, or a glTF file (`.gltf`, `.glb`) as a scene of its own.
pub fn load_scene(path: &Path) -> Result<Scene, Diagnostics> {
    if is_gltf(path) {
        return Ok(scene_from_model(path, crate::gltf::load_model(path)?));
    }
    load_scene_source(read_source(path, "Scene")?)
}

/// Whether a path names a glTF file, by its extension.
pub fn is_gltf(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// A glTF file as a whole scene: its objects, its lights (else a default sun), its cameras
/// (else one that frames the model's bounds). Objects are tagged `gltf`.
pub fn scene_from_model(path: &Path, model: Model) -> Scene {
    let mut scene = Scene::empty();
    scene.path = path.to_path_buf();
    scene.cameras.clear();
    add_model(&mut scene, model, "", Mat4::IDENTITY, &["gltf".to_owned()]);
    pose_at_zero(&mut scene);
    if scene.lights.is_empty() {
        scene
            .lights
            .push(Light::Directional { direction: Vec3::new(-0.4, -1.0, -0.3).normalize(), color: Vec3::splat(2.5) });
    }
    scene.lights.truncate(MAX_LIGHTS);
    if scene.cameras.is_empty() {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for o in &scene.objects {
            lo = lo.min(o.bounds.0);
            hi = hi.max(o.bounds.1);
        }
        scene.cameras.push(frame_bounds(lo, hi));
    }
    scene
}

/// A camera looking at a box from above and in front, far enough to see all of it.
pub fn frame_bounds(lo: Vec3, hi: Vec3) -> Camera {
    let (lo, hi) =
        if lo.x <= hi.x && lo.is_finite() && hi.is_finite() { (lo, hi) } else { (Vec3::splat(-1.0), Vec3::ONE) };
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-3);
    let fov_y: f32 = 45.0;
    let distance = radius / (fov_y.to_radians() * 0.5).sin() * 1.05;
    Camera {
        name: "default".into(),
        eye: centre + Vec3::new(0.5, 0.45, 1.0).normalize() * distance,
        target: centre,
        up: Vec3::Y,
        fov_y,
        near: (distance - radius).max(distance * 0.01),
        far: distance + radius * 2.0,
        jitter: 0,
        projection: crate::desc::Projection::Perspective,
    }
}

/// Appends a model's meshes, materials, objects (named `prefix/node/primitive`, at
/// `transform` times their own), lights and cameras to a scene.
fn add_model(scene: &mut Scene, model: Model, prefix: &str, transform: Mat4, tags: &[String]) {
    let (mesh0, material0) = (scene.meshes.len(), scene.materials.len());
    // The model's animated nodes join the scene's rig; what hangs from them follows.
    let anim = &mut scene.animation;
    let node0 = anim.rig.nodes.len();
    anim.rig.nodes.extend(model.rig.nodes.iter().cloned().map(|mut n| {
        n.parent = n.parent.map(|p| p + node0);
        n
    }));
    let motion = |anim: &crate::scene::animation::Animation, node: Option<usize>| {
        node.map(|n| crate::scene::animation::Motion::new(&anim.rig, node0 + n, transform))
    };
    anim.objects.resize(scene.objects.len(), None);
    anim.cameras.resize(scene.cameras.len(), None);
    anim.lights.resize(scene.lights.len(), None);
    for obj in &model.objects {
        let m = motion(anim, obj.node);
        anim.objects.push(m);
    }
    for &n in &model.camera_nodes {
        let m = motion(anim, n);
        anim.cameras.push(m);
    }
    for &n in &model.light_nodes {
        let m = motion(anim, n);
        anim.lights.push(m);
    }
    scene.warnings.extend(model.warnings.clone());
    // Deforming objects, their joints as nodes of the scene's rig.
    let object0 = scene.objects.len();
    anim.deformers.extend(model.deformers.iter().cloned().map(|mut d| {
        d.object += object0;
        d.joints.iter_mut().for_each(|j| j.0 += node0);
        d
    }));
    for (o, obj) in model.objects.iter().enumerate() {
        let world = transform * obj.world;
        let name = if prefix.is_empty() { obj.name.clone() } else { format!("{prefix}/{}", obj.name) };
        // Node names need not be unique in glTF; object names must be.
        let name = if scene.objects.iter().any(|x| x.name == name) { format!("{name}#{o}") } else { name };
        scene.objects.push(Object {
            name,
            mesh: mesh0 + obj.mesh,
            material: material0 + obj.material,
            world,
            spin: Vec3::ZERO,
            tags: tags.to_vec(),
            bounds: world_bounds(&world, model.meshes[obj.mesh].bounds()),
            visible: true,
        });
    }
    scene.meshes.extend(model.meshes);
    scene.materials.extend(model.materials);
    scene.lights.extend(model.lights.iter().map(|l| l.transformed(&transform)));
    let anim = &mut scene.animation;
    anim.lights.truncate(scene.lights.len());
    for mut c in model.cameras {
        c.eye = transform.transform_point3(c.eye);
        c.target = transform.transform_point3(c.target);
        c.up = transform.transform_vector3(c.up).normalize_or(Vec3::Y);
        scene.cameras.push(c);
    }
    scene.animation.cameras.truncate(scene.cameras.len());
    scene.images.extend(model.images);
    scene.files.extend(model.files);
}

/// [`load_scene`] for text in memory; `source.path` resolves the files it names.
pub fn load_scene_source(source: Source) -> Result<Scene, Diagnostics> {
    let path = source.path.clone();
    let path = path.as_path();
    let parsed: Parsed<SceneDesc> = parse_str(source, "Scene")?;
    let mut diags = Diagnostics::default();
    let desc = &parsed.value;

    let meshes = unique(&parsed, &mut diags, "meshes", desc.meshes.iter().map(|m| m.name.as_str()));
    let materials = unique(&parsed, &mut diags, "materials", desc.materials.iter().map(|m| m.name.as_str()));
    unique(&parsed, &mut diags, "objects", desc.objects.iter().map(|m| m.name.as_str()));
    unique(&parsed, &mut diags, "cameras", desc.cameras.iter().map(|m| m.name.as_str()));
    unique(&parsed, &mut diags, "planes", desc.planes.iter().map(|m| m.name.as_str()));
    check_meshes(&parsed, &mut diags);
    check_material_files(&parsed, path, &mut diags);
    check_objects(&parsed, &meshes, &materials, &mut diags);
    check_lights_and_cameras(&parsed, &mut diags);
    keys::check(&parsed, &mut diags);
    check_planes(&parsed, &mut diags);
    let models = load_models(&parsed, path, &mut diags);
    unique(&parsed, &mut diags, "models", desc.models.iter().map(|m| m.name.as_str()));
    if diags.has_errors() {
        return Err(diags);
    }

    let meshes_data: Vec<MeshData> = desc.meshes.iter().map(|m| MeshData::generate(&m.name, &m.shape)).collect();
    let objects = desc.objects.iter().map(|o| object(o, &meshes, &materials, &meshes_data)).collect();
    let mut scene = Scene {
        path: path.to_path_buf(),
        meshes: meshes_data,
        materials: desc.materials.iter().map(|m| material(path, m)).collect(),
        objects,
        lights: desc.lights.iter().map(light).collect(),
        light_names: desc.lights.iter().enumerate().filter_map(|(i, l)| Some((l.name()?.to_owned(), i))).collect(),
        cameras: desc.cameras.iter().map(cameras::camera).collect(),
        planes: desc
            .planes
            .iter()
            .map(|p| (p.name.clone(), Plane::from_point_normal(p.point.into(), p.normal.into())))
            .collect::<BTreeMap<_, _>>(),
        images: BTreeMap::new(),
        files: Vec::new(),
        animation: Default::default(),
        warnings: Default::default(),
    };
    keys::build(desc, &mut scene.animation);
    for (m, file, model) in models {
        place_model(&mut scene, m, file, model);
    }
    pose_at_zero(&mut scene);
    Ok(scene)
}

/// The glTF models the scene places, loaded; a missing or foreign file is reported.
fn load_models<'a>(
    parsed: &'a Parsed<SceneDesc>,
    path: &Path,
    diags: &mut Diagnostics,
) -> Vec<(&'a ModelDesc, PathBuf, Model)> {
    let mut models = Vec::new();
    for (i, m) in parsed.value.models.iter().enumerate() {
        let file = resolve(path, &m.file);
        if !crate::source::is_file(&file) {
            diags.push(parsed.error(
                Code::MissingFile,
                &format!("models[{i}].file"),
                format!("model `{}` does not exist", file.display()),
            ));
        } else if !is_gltf(&file) {
            diags.push(parsed.error(
                Code::WrongUse,
                &format!("models[{i}].file"),
                format!("model `{}` is not a .gltf or .glb file", file.display()),
            ));
        } else {
            match crate::gltf::load_model(&file) {
                Ok(model) => models.push((m, file, model)),
                Err(e) => diags.extend(e),
            }
        }
    }
    models
}

/// One object of the scene file, placed.
fn object(
    o: &ObjectDesc,
    meshes: &HashMap<&str, usize>,
    materials: &HashMap<&str, usize>,
    meshes_data: &[MeshData],
) -> Object {
    let mesh = meshes[o.mesh.as_str()];
    let r = o.rotation.map(f32::to_radians);
    let world = Mat4::from_scale_rotation_translation(
        Vec3::from(o.scale),
        Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0]),
        Vec3::from(o.translation),
    );
    Object {
        name: o.name.clone(),
        mesh,
        material: materials[o.material.as_str()],
        world,
        spin: Vec3::from(o.spin),
        tags: o.tags.clone(),
        bounds: world_bounds(&world, meshes_data[mesh].bounds()),
        visible: true,
    }
}

/// One material of the scene file; its textures resolve against the scene's folder.
fn material(path: &Path, m: &MaterialDesc) -> Material {
    Material {
        name: m.name.clone(),
        textures: m.textures.iter().map(|(k, v)| (k.clone(), resolve(path, v))).collect(),
        color: m.color,
        shininess: m.shininess,
        specular: m.specular,
        uv_scale: m.uv_scale,
        emissive: m.emissive,
        pbr: Pbr {
            base_color: m.color,
            metallic: m.metallic,
            roughness: m.roughness,
            emissive: [m.color[0] * m.emissive, m.color[1] * m.emissive, m.color[2] * m.emissive],
            alpha: m.alpha,
            alpha_cutoff: m.alpha_cutoff,
            double_sided: m.double_sided,
            ..Pbr::default()
        },
        texture_info: m
            .textures
            .keys()
            .map(|k| {
                let t = [[m.uv_scale, 0.0, 0.0], [0.0, m.uv_scale, 0.0]];
                (k.clone(), TextureInfo { transform: t, ..TextureInfo::default() })
            })
            .collect(),
    }
}

/// Places a loaded model: its objects (spinning as the model does) and their meshes and
/// materials join the scene; the scene file keeps its own lights and cameras.
fn place_model(scene: &mut Scene, m: &ModelDesc, file: PathBuf, model: Model) {
    let r = m.rotation.map(f32::to_radians);
    let transform = Mat4::from_scale_rotation_translation(
        Vec3::from(m.scale),
        Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0]),
        Vec3::from(m.translation),
    );
    let (lights, cameras) = (scene.lights.len(), scene.cameras.len());
    let first = scene.objects.len();
    add_model(scene, model, &m.name, transform, &m.tags);
    for o in &mut scene.objects[first..] {
        o.spin = Vec3::from(m.spin);
    }
    // A placed model brings its meshes and materials; the scene file keeps its own
    // lights and cameras.
    scene.lights.truncate(lights);
    scene.cameras.truncate(cameras);
    scene.files.push(file);
}

/// Animated objects take their pose (and bounds) at time 0, which selections by plane side
/// judge.
fn pose_at_zero(scene: &mut Scene) {
    for o in 0..scene.objects.len() {
        if let Some(m) = scene.animation.object(o) {
            let world = m.world(&scene.animation.rig, 0.0);
            let obj = &mut scene.objects[o];
            obj.world = world;
            obj.bounds = world_bounds(&world, scene.meshes[obj.mesh].bounds());
        }
    }
}

fn light(l: &LightDesc) -> Light {
    match l {
        LightDesc::Directional { direction, color, intensity, .. } => Light::Directional {
            direction: Vec3::from(*direction).normalize_or_zero(),
            color: Vec3::from(*color) * *intensity,
        },
        LightDesc::Point { position, color, intensity, range, .. } => {
            Light::Point { position: (*position).into(), color: Vec3::from(*color) * *intensity, range: *range }
        }
        LightDesc::Spot { position, direction, color, intensity, range, inner_cone, outer_cone, .. } => Light::Spot {
            position: (*position).into(),
            direction: Vec3::from(*direction).normalize_or_zero(),
            color: Vec3::from(*color) * *intensity,
            range: *range,
            cos_cone: (inner_cone.to_radians().cos(), outer_cone.to_radians().cos()),
        },
    }
}
