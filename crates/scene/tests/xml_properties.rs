//! Every property type, every transform operation and the typed queries of `Object`.

use std::path::PathBuf;

use glam::{DMat4, DVec3, DVec4};
use turbid_scene::xml::{load_str, Object, SceneTree, SpectrumValue, Tag, Value};

fn scene_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenes/inline.xml")
}

fn load(text: &str) -> SceneTree {
    load_str(text, &scene_path(), &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The first child object of the root.
fn first(tree: &SceneTree) -> &Object {
    tree.object(tree.root_object().children[0].object)
}

fn close(a: DMat4, b: DMat4) {
    assert!(a.abs_diff_eq(b, 1e-12), "\n{a}\n!=\n{b}");
}

#[test]
fn every_property_type() {
    let tree = load(
        r#"<scene version="3.0.0">
            <shape type="test">
                <float name="f" value="0.5"/>
                <float name="f_int" value="3"/>
                <integer name="i" value="-7"/>
                <boolean name="b" value="True"/>
                <string name="s" value="hello world"/>
                <point name="p" x="1" y="2" z="3"/>
                <point name="p_value" value="4, 5 6"/>
                <point name="p_one" value="2"/>
                <vector name="v" x="1"/>
                <rgb name="c" value="0.1, 0.2, 0.3"/>
                <rgb name="grey" value="0.5"/>
                <spectrum name="u" value="2.5"/>
                <spectrum name="pairs" value="400:0.1, 500:0.2,600:0.3"/>
                <transform name="t"><translate x="1"/></transform>
            </shape>
        </scene>"#,
    );
    let o = first(&tree);
    assert_eq!((o.tag, o.plugin.as_str()), (Tag::Shape, "test"));
    assert_eq!(o.float("f").unwrap(), Some(0.5));
    assert_eq!(o.float("f_int").unwrap(), Some(3.0));
    assert_eq!(o.value("f_int"), Some(&Value::Float(3.0)));
    assert_eq!(o.integer("i").unwrap(), Some(-7));
    assert_eq!(
        o.float("i").unwrap(),
        Some(-7.0),
        "an integer reads as a float"
    );
    assert_eq!(
        o.integer("f_int").unwrap(),
        Some(3),
        "an integral float reads as an integer"
    );
    assert!(o.integer("f").is_err());
    assert_eq!(o.boolean("b").unwrap(), Some(true));
    assert_eq!(o.string("s").unwrap(), Some("hello world"));
    assert_eq!(o.point("p").unwrap(), Some([1.0, 2.0, 3.0]));
    assert_eq!(o.point("p_value").unwrap(), Some([4.0, 5.0, 6.0]));
    assert_eq!(o.point("p_one").unwrap(), Some([2.0; 3]));
    assert_eq!(o.value("v"), Some(&Value::Vector([1.0, 0.0, 0.0])));
    assert_eq!(o.vector("v").unwrap(), Some([1.0, 0.0, 0.0]));
    assert_eq!(o.value("c"), Some(&Value::Rgb([0.1, 0.2, 0.3])));
    assert_eq!(o.value("grey"), Some(&Value::Rgb([0.5; 3])));
    assert_eq!(
        o.value("u"),
        Some(&Value::Spectrum(SpectrumValue::Uniform(2.5)))
    );
    assert_eq!(
        o.value("pairs"),
        Some(&Value::Spectrum(SpectrumValue::Pairs(vec![
            (400.0, 0.1),
            (500.0, 0.2),
            (600.0, 0.3)
        ])))
    );
    close(
        o.transform_or_identity("t").unwrap(),
        DMat4::from_translation(DVec3::X),
    );
    assert!(o.unused_properties().is_empty());
    assert!(tree.check_unused().is_empty());
}

#[test]
fn defaults_mismatches_and_unused() {
    let tree = load(
        r#"<scene version="3.0.0">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.5"/>
                <float name="typo" value="1"/>
                <string name="mode" value="x"/>
            </bsdf>
        </scene>"#,
    );
    let o = first(&tree);
    assert_eq!(o.float_or("absent", 2.0).unwrap(), 2.0);
    assert_eq!(o.integer_or("absent", 4).unwrap(), 4);
    assert!(o.boolean_or("absent", true).unwrap());
    assert_eq!(o.string_or("absent", "d").unwrap(), "d");
    assert_eq!(o.transform_or_identity("absent").unwrap(), DMat4::IDENTITY);
    assert_eq!(o.point("absent").unwrap(), None);
    // has() and property_loc() do not mark a property used.
    assert!(o.has("mode") && !o.has("absent"));
    assert_eq!(o.property_loc("mode").unwrap().line, 5);
    // A type mismatch names file, line, plugin and parameter.
    let e = o.float("reflectance").unwrap_err();
    let text = e.to_string();
    assert!(text.contains("inline.xml:3:"), "{text}");
    assert!(
        text.contains("diffuse 'reflectance'") && text.contains("<rgb>"),
        "{text}"
    );
    assert_eq!(o.string("mode").unwrap(), Some("x"));
    // `reflectance` was read (even though as the wrong type); only `typo` is left.
    let unused = tree.check_unused();
    assert_eq!(unused.len(), 1);
    let text = unused[0].to_string();
    assert!(
        text.contains("inline.xml:4:") && text.contains("diffuse 'typo'"),
        "{text}"
    );
    assert_eq!(o.unused_properties()[0].0, "typo");
    o.mark_used("typo");
    assert!(tree.check_unused().is_empty());
}

#[test]
fn children_keep_names_and_order() {
    let tree = load(
        r#"<scene version="3.0.0">
            <shape type="sphere">
                <bsdf type="diffuse"/>
                <medium type="homogeneous" name="interior"/>
                <emitter type="area"/>
                <spectrum type="blackbody" name="radiance_spd">
                    <float name="temperature" value="5000"/>
                </spectrum>
            </shape>
        </scene>"#,
    );
    let shape = first(&tree);
    let kinds: Vec<(Tag, Option<&str>)> = shape
        .children
        .iter()
        .map(|c| (tree.object(c.object).tag, c.name.as_deref()))
        .collect();
    assert_eq!(
        kinds,
        [
            (Tag::Bsdf, None),
            (Tag::Medium, Some("interior")),
            (Tag::Emitter, None),
            (Tag::Spectrum, Some("radiance_spd"))
        ]
    );
    let bb = tree.object(shape.child("radiance_spd").unwrap().object);
    assert_eq!(bb.plugin, "blackbody");
    assert_eq!(bb.float("temperature").unwrap(), Some(5000.0));
    assert_eq!(tree.root_object().tag, Tag::Scene);
    assert_eq!(tree.root_object().plugin, "scene");
    assert_eq!(tree.root, tree.objects().next().unwrap().0);
}

fn transform_of(ops: &str) -> DMat4 {
    let tree = load(&format!(
        r#"<scene version="3.0.0"><shape type="t"><transform name="to_world">{ops}</transform></shape></scene>"#
    ));
    first(&tree).transform_or_identity("to_world").unwrap()
}

#[test]
fn every_transform_operation() {
    close(
        transform_of(r#"<translate x="1" y="-2" z="3"/>"#),
        DMat4::from_translation(DVec3::new(1.0, -2.0, 3.0)),
    );
    close(
        transform_of(r#"<translate value="1, -2, 3"/>"#),
        DMat4::from_translation(DVec3::new(1.0, -2.0, 3.0)),
    );
    close(
        transform_of(r#"<translate z="3"/>"#),
        DMat4::from_translation(DVec3::new(0.0, 0.0, 3.0)),
    );
    close(
        transform_of(r#"<scale value="2"/>"#),
        DMat4::from_scale(DVec3::splat(2.0)),
    );
    close(
        transform_of(r#"<scale value="1 2 3"/>"#),
        DMat4::from_scale(DVec3::new(1.0, 2.0, 3.0)),
    );
    close(
        transform_of(r#"<scale y="4"/>"#),
        DMat4::from_scale(DVec3::new(1.0, 4.0, 1.0)),
    );
    // Counter-clockwise about the axis: +X goes to +Y under 90° about +Z.
    let r = transform_of(r#"<rotate z="1" angle="90"/>"#);
    assert!(r.transform_vector3(DVec3::X).abs_diff_eq(DVec3::Y, 1e-12));
    close(
        transform_of(r#"<rotate value="0, 2, 0" angle="30"/>"#),
        DMat4::from_rotation_y(30f64.to_radians()),
    );
    let m16 = transform_of(r#"<matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>"#);
    close(m16, DMat4::from_translation(DVec3::new(5.0, 6.0, 7.0)));
    let m9 = transform_of(r#"<matrix value="0 -1 0, 1 0 0, 0 0 1"/>"#);
    close(m9, DMat4::from_rotation_z(90f64.to_radians()));
    // lookat: columns (left = cross(up, dir), up', dir, origin).
    let l = transform_of(r#"<lookat origin="1, 2, 3" target="1, 2, 4" up="0, 1, 0"/>"#);
    close(
        l,
        DMat4::from_cols(
            DVec4::new(1.0, 0.0, 0.0, 0.0),
            DVec4::new(0.0, 1.0, 0.0, 0.0),
            DVec4::new(0.0, 0.0, 1.0, 0.0),
            DVec4::new(1.0, 2.0, 3.0, 1.0),
        ),
    );
    let l = transform_of(r#"<lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>"#);
    assert!(
        l.col(0).abs_diff_eq(DVec4::new(-1.0, 0.0, 0.0, 0.0), 1e-12),
        "+X is left"
    );
    // Without `up`, or with `up` parallel to the view direction, a perpendicular one is picked.
    for up in ["", r#"up="0, 0, 2""#] {
        let l = transform_of(&format!(
            r#"<lookat origin="0, 0, 0" target="0, 0, 3" {up}/>"#
        ));
        assert!(l.col(2).abs_diff_eq(DVec4::Z, 1e-12));
        assert!(l.col(0).truncate().dot(DVec3::Z).abs() < 1e-12);
        assert!((l.col(0).truncate().cross(l.col(1).truncate()) - DVec3::Z).length() < 1e-12);
    }
}

#[test]
fn transform_operations_compose_left_to_right() {
    // Each operation is left-multiplied: scale first, then rotate, then translate.
    let m = transform_of(
        r#"<scale value="2"/>
           <rotate y="1" angle="90"/>
           <translate x="1" y="2" z="3"/>"#,
    );
    let expected = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
        * DMat4::from_rotation_y(90f64.to_radians())
        * DMat4::from_scale(DVec3::splat(2.0));
    close(m, expected);
    let p = m.transform_point3(DVec3::X);
    assert!(p.abs_diff_eq(DVec3::new(1.0, 2.0, 1.0), 1e-12), "{p}");
}

#[test]
fn filenames_resolve_to_absolute_paths() {
    let tree = load(
        r#"<scene version="3.0.0">
            <path value="../meshes"/>
            <shape type="obj"><string name="filename" value="quad.obj"/></shape>
            <shape type="obj"><string name="filename" value="../meshes/quad.obj"/></shape>
            <emitter type="area"><spectrum name="radiance" filename="parts/deeper/flat.spd"/></emitter>
        </scene>"#,
    );
    let root = tree.root_object();
    for child in &root.children[..2] {
        let file = tree
            .object(child.object)
            .string("filename")
            .unwrap()
            .unwrap();
        let file = PathBuf::from(file);
        assert!(file.is_absolute() && file.is_file(), "{}", file.display());
        assert!(file.ends_with("quad.obj"));
    }
    let e = tree.object(root.children[2].object);
    match e.value("radiance") {
        Some(Value::Spectrum(SpectrumValue::File(f))) => {
            assert!(f.is_absolute() && f.ends_with("parts/deeper/flat.spd"))
        }
        other => panic!("{other:?}"),
    }
}
