//! The glTF loader's results on the files `examples/make_models.rs` writes, against values
//! worked out here from how those files are built.

mod common;

use glam::{Mat4, Quat, Vec3};
use tidegraph::desc::{Address, AlphaMode, Filter, Semantic};
use tidegraph::gltf::load_model;
use tidegraph::scene_file::load_scene;

fn near(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-4
}

#[test]
fn hierarchy_multiplies_node_transforms_with_non_uniform_scale() {
    let m = load_model(&common::repo().join("tests/gltf/hierarchy.gltf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.objects.len(), 1);
    let expected = Mat4::from_scale(Vec3::new(2.0, 1.0, 0.5))
        * Mat4::from_translation(Vec3::X)
        * Mat4::from_quat(Quat::from_rotation_z(std::f32::consts::FRAC_PI_2));
    let world = m.objects[0].world;
    assert!(world.abs_diff_eq(expected, 1e-5), "{world:?}");
    // The cube's corner (0.5, 0.5, 0.5): turned to (-0.5, 0.5, 0.5), moved to x 0.5, scaled.
    assert!(near(world.transform_point3(Vec3::splat(0.5)), Vec3::new(1.0, 0.5, 0.25)));
    let mesh = &m.meshes[m.objects[0].mesh];
    assert_eq!((mesh.vertices.len(), mesh.indices.len()), (24, 36), "u16 indices of a 24-vertex cube");
    assert!(mesh.generated.contains(&Semantic::Tangent) && !mesh.generated.contains(&Semantic::Normal));
    assert_eq!(m.materials[m.objects[0].material].name, "red");
    assert_eq!(m.materials[0].pbr.base_color, [0.8, 0.1, 0.1, 1.0]);
    assert_eq!((m.materials[0].pbr.metallic, m.materials[0].pbr.roughness), (0.0, 0.6));
    // The camera at (0, 1, 6) looking down -z, and the point light.
    assert_eq!(m.cameras.len(), 1);
    assert!(near(m.cameras[0].eye, Vec3::new(0.0, 1.0, 6.0)));
    assert!(near(m.cameras[0].target - m.cameras[0].eye, Vec3::NEG_Z));
    assert!((m.cameras[0].fov_y - 0.8f32.to_degrees()).abs() < 1e-3);
    match m.lights[..] {
        [tidegraph::scene::Light::Point { position, color, range }] => {
            assert!(near(position, Vec3::new(0.0, 3.0, 2.0)));
            assert!(near(color, Vec3::new(20.0, 18.0, 16.0)));
            assert_eq!(range, 12.0);
        }
        ref l => panic!("{l:?}"),
    }
}

#[test]
fn glb_quad_has_u32_indices_images_and_generated_tangents_along_u() {
    let m = load_model(&common::repo().join("tests/gltf/normal_quad.glb")).unwrap_or_else(|e| panic!("{e}"));
    let mesh = &m.meshes[0];
    assert_eq!(mesh.indices, vec![0, 3, 2, 0, 2, 1]);
    assert!(mesh.generated.contains(&Semantic::Tangent));
    for (v, t) in mesh.vertices.iter().zip(&mesh.tangents) {
        // u runs along +x and v along +z: the tangent is +x, and the bitangent
        // (w times normal x tangent) points where v shrinks, towards the image's top (glTF's
        // normal maps have +y up; its texture coordinates start at the top).
        assert!(near(Vec3::from_slice(&t[..3]), Vec3::X), "{t:?}");
        assert!(near(Vec3::from(v.normal).cross(Vec3::X) * t[3], Vec3::NEG_Z), "{t:?}");
    }
    assert_eq!(m.images.len(), 2);
    assert_eq!(m.images[0].1.width(), 4);
    let mat = &m.materials[0];
    assert_eq!(mat.textures.keys().collect::<Vec<_>>(), ["base_color", "normal"]);
    let info = mat.texture_info["normal"];
    assert_eq!((info.sampler.mag, info.sampler.wrap), (Filter::Nearest, [Address::Repeat; 2]));
}

#[test]
fn missing_normals_are_flat_and_alpha_modes_are_kept() {
    let m = load_model(&common::repo().join("tests/gltf/alpha.gltf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.objects.len(), 2);
    for o in &m.objects {
        let mesh = &m.meshes[o.mesh];
        assert!(mesh.generated.contains(&Semantic::Normal), "{}", o.name);
        assert!(mesh.vertices.iter().all(|v| near(Vec3::from(v.normal), Vec3::Z)), "{}", o.name);
        assert_eq!(mesh.tangents.len(), mesh.vertices.len());
    }
    // The unindexed primitive: one index per corner.
    assert_eq!(m.meshes[0].indices, (0..6).collect::<Vec<u32>>());
    assert!(m.meshes[0].has(Semantic::Uv0) && !m.meshes[1].has(Semantic::Uv0));
    let (cut, glass) = (&m.materials[0].pbr, &m.materials[1].pbr);
    assert_eq!((cut.alpha, cut.alpha_cutoff, cut.double_sided), (AlphaMode::Mask, 0.5, true));
    assert_eq!((glass.alpha, glass.double_sided), (AlphaMode::Blend, false));
    // External buffer and image are named for the watcher.
    assert_eq!(m.files.len(), 2);
}

#[test]
fn a_gltf_scene_without_lights_or_cameras_gets_a_sun_and_a_framing_camera() {
    let s = load_scene(&common::repo().join("tests/gltf/alpha.gltf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.cameras.len(), 1);
    let c = &s.cameras[0];
    // Every object's bounds inside the camera's view: each corner projects into clip space.
    let vp = c.projection(1.0) * c.view();
    for o in &s.objects {
        for p in [o.bounds.0, o.bounds.1] {
            let clip = vp * p.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            assert!(ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z), "{p} at {ndc}");
        }
    }
    assert!(s.objects.iter().all(|o| o.tags == ["gltf"]));
}

#[test]
fn validate_accepts_good_gltf_files() {
    for f in [
        "tests/gltf/hierarchy.gltf",
        "tests/gltf/normal_quad.glb",
        "tests/gltf/alpha.gltf",
        "assets/models/spheres.glb",
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(["validate", f])
            .current_dir(common::repo())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{f}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn a_ron_scene_places_models_with_a_transform_and_tags() {
    let dir = tempfile::tempdir().unwrap();
    let file = common::repo().join("tests/gltf/hierarchy.gltf");
    let scene = dir.path().join("s.ron");
    std::fs::write(
        &scene,
        format!(
            "Scene(meshes: [(name: \"cube\", shape: Cube(size: 1.0))], materials: [(name: \"m\")],\n objects: [(name: \"box\", mesh: \"cube\", material: \"m\")],\n cameras: [(name: \"main\", eye: (0.0, 0.0, 5.0), target: (0.0, 0.0, 0.0))],\n models: [(name: \"robot\", file: {file:?}, translation: (0.0, 10.0, 0.0), tags: [\"robot\"])])"
        ),
    )
    .unwrap();
    let s = load_scene(&scene).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.objects.len(), 2);
    let o = &s.objects[1];
    assert_eq!((o.name.as_str(), o.tags.as_slice()), ("robot/arm/0", &["robot".to_owned()][..]));
    assert!(near(o.world.transform_point3(Vec3::splat(0.5)), Vec3::new(1.0, 10.5, 0.25)));
    // The model's own camera and light stay out of a RON scene.
    assert_eq!((s.cameras.len(), s.lights.len()), (1, 0));
    assert_eq!(s.materials[o.material].name, "red");
}
