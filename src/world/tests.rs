//! The world without a GPU: handles, the journal, names.

use glam::{Mat4, Vec3};

use super::*;
use crate::scene::Material;

fn box_mesh() -> MeshData {
    MeshData::generate("box", &crate::desc::Shape::Cube { size: 1.0 })
}

fn material() -> Material {
    crate::scene_file::load_scene_source(crate::diag::Source::new(
        "w.ron",
        r#"Scene(materials: [(name: "m")], cameras: [(name: "c", eye: (0.0, 0.0, 3.0), target: (0.0, 0.0, 0.0))])"#
            .into(),
    ))
    .unwrap()
    .materials
    .remove(0)
}

#[test]
fn stale_handles_are_errors_never_another_item() {
    let mut w = World::new();
    let (mesh, mat) = (w.add_mesh(box_mesh()), w.add_material(material()));
    let a = w.add_object(ObjectSpec::new(mesh, mat).named("a")).unwrap();
    w.remove_object(a).unwrap();
    let b = w.add_object(ObjectSpec::new(mesh, mat).named("b")).unwrap();
    assert_eq!(a.index(), b.index(), "the slot is reused");
    let e = w.set_transform(a, Mat4::IDENTITY).unwrap_err();
    assert!(matches!(e, WorldError::Stale { kind: "object", .. }), "{e}");
    assert!(e.to_string().contains("is stale"), "{e}");
    assert_eq!(w.transform(b).unwrap(), Mat4::IDENTITY, "b untouched");
    assert!(w.remove_object(a).is_err());
    assert_eq!(w.object_count(), 1);
}

#[test]
fn moving_keeps_bounds_and_journals_a_move() {
    let mut w = World::new();
    let (mesh, mat) = (w.add_mesh(box_mesh()), w.add_material(material()));
    let o = w.add_object(ObjectSpec::new(mesh, mat).tagged(["solid"])).unwrap();
    let at = w.revision();
    w.set_transform(o, Mat4::from_translation(Vec3::new(5.0, 0.0, 0.0))).unwrap();
    let changes = w.changes_since(at).unwrap();
    assert_eq!(changes, [Change { kind: ItemKind::Object, index: o.index() as u32, what: What::Moved }]);
    let (lo, hi) = w.object(o).unwrap().bounds;
    assert_eq!((lo.x, hi.x), (4.5, 5.5));
}

#[test]
fn meshes_and_materials_in_use_are_not_removed() {
    let mut w = World::new();
    let (mesh, mat) = (w.add_mesh(box_mesh()), w.add_material(material()));
    let o = w.add_object(ObjectSpec::new(mesh, mat).named("crate")).unwrap();
    let e = w.remove_mesh(mesh).unwrap_err();
    assert!(e.to_string().contains("still used by crate"), "{e}");
    w.remove_object(o).unwrap();
    w.remove_mesh(mesh).unwrap();
    w.remove_material(mat).unwrap();
    assert!(w.add_object(ObjectSpec::new(mesh, mat)).is_err(), "a removed mesh is stale");
}

#[test]
fn groups_grow_shrink_and_go() {
    let mut w = World::new();
    let (mesh, mat) = (w.add_mesh(box_mesh()), w.add_material(material()));
    let t = |x: f32| Mat4::from_translation(Vec3::X * x);
    let g = w
        .add_group(GroupSpec {
            name: "boats".into(),
            mesh,
            material: mat,
            transforms: vec![t(0.0), t(1.0)],
            tags: vec!["solid".into()],
        })
        .unwrap();
    assert_eq!(w.object_count(), 2);
    w.set_group_transforms(g, &[t(2.0), t(3.0), t(4.0)]).unwrap();
    assert_eq!(w.object_count(), 3);
    let third = w.group_members(g).unwrap()[2];
    assert_eq!(w.object(third).unwrap().name, "boats[2]");
    assert_eq!(w.object(third).unwrap().tags, ["solid"]);
    w.set_group_transforms(g, &[t(5.0)]).unwrap();
    assert_eq!(w.object_count(), 1);
    w.remove_group(g).unwrap();
    assert_eq!(w.object_count(), 0);
    assert!(w.group_members(g).is_err());
}

#[test]
fn lights_turn_off_and_keep_their_names() {
    let mut w = World::new();
    let sun = Light::Directional { direction: -Vec3::Y, color: Vec3::ONE };
    let l = w.add_light(LightSpec::new(sun).named("sun")).unwrap();
    assert!(w.add_light(LightSpec::new(sun).named("sun")).is_err(), "names are unique");
    w.set_light_enabled(l, false).unwrap();
    assert!(matches!(w.scene().lights[l.index()], Light::Directional { color, .. } if color == Vec3::ZERO));
    assert_eq!(w.light_named("sun"), Some(l));
    w.set_light_enabled(l, true).unwrap();
    assert_eq!(w.scene().lights[l.index()], sun);
    w.remove_light(l).unwrap();
    assert_eq!(w.light_named("sun"), None);
}

#[test]
fn a_scene_fills_a_world_slot_for_index() {
    let scene = crate::scene_file::load_scene(&crate::source::normalize(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/pool.ron"),
    ))
    .unwrap();
    let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
    let w = World::from_scene(scene);
    for (i, n) in names.iter().enumerate() {
        assert_eq!(w.object_named(n).map(|h| h.index()), Some(i), "{n}");
    }
    assert!(w.scene().cameras.iter().all(|c| w.camera_named(&c.name).is_some()));
    assert!(!w.scene().planes.is_empty() && w.scene().planes.keys().all(|n| w.plane_named(n).is_some()));
}
