//! The builder: Mitsuba plugins become the right render types, and bad values are errors that
//! name file, line and parameter.

use std::path::Path;
use turbid_render::bsdf::Bsdf;
use turbid_render::integrator::Integrator;
use turbid_render::light::Light;
use turbid_render::spectrum::Spectrum;
use turbid_render::texture::Texture;
use turbid_scene::build::{build_scene, BuildOptions, LoadedScene};
use turbid_scene::xml::{load_str, XmlError};

fn scene(body: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="45"/><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
{body}
</scene>"#
    )
}

fn build(body: &str) -> Result<LoadedScene, XmlError> {
    let tree = load_str(&scene(body), Path::new("test.xml"), &[])?;
    build_scene(&tree, &BuildOptions::default())
}

fn first_bsdf(body: &str) -> Bsdf {
    build(&format!(r#"<shape type="sphere">{body}</shape>"#))
        .unwrap()
        .scene
        .bsdfs[0]
        .clone()
}

#[test]
fn bsdf_plugins() {
    assert!(
        matches!(first_bsdf(r#"<bsdf type="diffuse"/>"#), Bsdf::Diffuse { reflectance: Texture::Constant(Spectrum::Constant(v)) } if v == 0.5)
    );
    assert!(matches!(
        first_bsdf(r#"<bsdf type="conductor"><string name="material" value="Au"/></bsdf>"#),
        Bsdf::Conductor(_)
    ));
    assert!(matches!(
        first_bsdf(
            r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>"#
        ),
        Bsdf::RoughConductor(_)
    ));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="dielectric"><string name="int_ior" value="water"/></bsdf>"#),
        Bsdf::Dielectric(_)
    ));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="thindielectric"/>"#),
        Bsdf::ThinDielectric(_)
    ));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="roughdielectric"><float name="alpha" value="0.2"/></bsdf>"#),
        Bsdf::RoughDielectric(_)
    ));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="plastic"/>"#),
        Bsdf::Plastic(_)
    ));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="roughplastic"/>"#),
        Bsdf::RoughPlastic(_)
    ));
    assert!(matches!(first_bsdf(r#"<bsdf type="null"/>"#), Bsdf::Null));
    assert!(matches!(
        first_bsdf(r#"<bsdf type="twosided"><bsdf type="diffuse"/></bsdf>"#),
        Bsdf::TwoSided(_)
    ));
    // Dispersion laws and spectra as indices.
    let b = first_bsdf(
        r#"<bsdf type="dielectric"><spectrum name="int_ior" type="cauchy"><float name="a" value="1.5"/><float name="b" value="0.0042"/></spectrum></bsdf>"#,
    );
    let Bsdf::Dielectric(d) = b else { panic!() };
    assert!(d.is_dispersive());
    let b = first_bsdf(
        r#"<bsdf type="dielectric"><spectrum name="int_ior" value="400:1.53, 700:1.51"/></bsdf>"#,
    );
    let Bsdf::Dielectric(d) = b else { panic!() };
    assert!(d.is_dispersive());
}

#[test]
fn emitter_and_integrator_plugins() {
    let s = build(
        r#"<integrator type="whitted"><integer name="split_depth" value="2"/><boolean name="rr" value="false"/></integrator>
<emitter type="point"><point name="position" value="0, 1, 0"/></emitter>
<emitter type="spot"><float name="cutoff_angle" value="30"/></emitter>
<emitter type="directional"><vector name="direction" value="0, -1, 0"/><float name="irradiance" value="2"/></emitter>
<emitter type="constant"><rgb name="radiance" value="0.1, 0.2, 0.3"/></emitter>
<shape type="rectangle"><emitter type="area"><spectrum name="radiance" value="400:1, 700:2"/></emitter></shape>"#,
    )
    .unwrap();
    assert!(
        matches!(s.settings.integrator, Integrator::Whitted(p) if p.split_depth == 2 && !p.rr && p.max_depth == 10)
    );
    assert_eq!(s.scene.lights.len(), 5);
    assert!(
        matches!(s.scene.lights[2], Light::Directional { irradiance: Spectrum::D65 { scale }, .. } if scale == 2.0)
    );
    assert!(matches!(
        &s.scene.lights[4],
        Light::Area {
            radiance: Spectrum::Table(_),
            ..
        }
    ));
}

fn error(body: &str) -> String {
    build(body).unwrap_err().to_string()
}

#[test]
fn bad_values_name_line_and_parameter() {
    let e = error(
        r#"<shape type="sphere"><bsdf type="dielectric"><string name="int_ior" value="unobtainium"/></bsdf></shape>"#,
    );
    assert!(
        e.starts_with("test.xml:3:") && e.contains("int_ior") && e.contains("unobtainium"),
        "{e}"
    );
    let e = error(
        r#"<shape type="sphere"><bsdf type="conductor"><string name="material" value="Kryptonite"/></bsdf></shape>"#,
    );
    assert!(e.contains("material") && e.contains("Kryptonite"), "{e}");
    let e = error(
        r#"<shape type="sphere"><bsdf type="roughconductor"><float name="alpha" value="-1"/></bsdf></shape>"#,
    );
    assert!(e.contains("alpha"), "{e}");
    let e = error(
        r#"<shape type="sphere"><bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf></shape>"#,
    );
    assert!(e.contains("distribution") && e.contains("phong"), "{e}");
    let e = error(
        r#"<shape type="sphere"><bsdf type="dielectric"><float name="int_ior" value="0"/></bsdf></shape>"#,
    );
    assert!(e.contains("int_ior"), "{e}");
    let e = error(
        r#"<emitter type="spot"><float name="cutoff_angle" value="30"/><float name="beam_width" value="40"/></emitter>"#,
    );
    assert!(e.contains("beam_width"), "{e}");
    let e = error(r#"<integrator type="path"><integer name="max_depth" value="-7"/></integrator>"#);
    assert!(e.contains("max_depth"), "{e}");
    let e = error(r#"<integrator type="bdpt"/>"#);
    assert!(e.contains("bdpt") && e.contains("volpath"), "{e}");
    let e = error(
        r#"<shape type="sphere"><bsdf type="diffuse"><float name="reflectance" value="1.5"/></bsdf></shape>"#,
    );
    assert!(e.contains("reflectance") && e.contains("[0, 1]"), "{e}");
}

#[test]
fn default_bsdf_is_black_on_emitters() {
    let s =
        build(r#"<shape type="sphere"/><shape type="rectangle"><emitter type="area"/></shape>"#)
            .unwrap();
    let refl = |i: usize| match &s.scene.bsdfs[s.scene.shapes[i].bsdf as usize] {
        Bsdf::Diffuse {
            reflectance: Texture::Constant(Spectrum::Constant(v)),
        } => *v,
        other => panic!("{other:?}"),
    };
    assert_eq!(refl(0), 0.5);
    assert_eq!(refl(1), 0.0);
}

#[test]
fn ocean_shape_with_automatic_roughness() {
    let s = build(
        r#"<shape type="ocean"><float name="wind_speed" value="10"/><integer name="resolution" value="32"/><float name="size" value="50"/>
<bsdf type="roughdielectric"><string name="alpha" value="auto"/><string name="int_ior" value="water"/></bsdf></shape>"#,
    )
    .unwrap();
    assert_eq!(s.scene.primitive_count(), 2 * 32 * 32);
    let Bsdf::RoughDielectric(_) = &s.scene.bsdfs[0] else {
        panic!("{:?}", s.scene.bsdfs[0])
    };
    let e = error(
        r#"<shape type="sphere"><bsdf type="roughdielectric"><string name="alpha" value="auto"/></bsdf></shape>"#,
    );
    assert!(e.contains("alpha") && e.contains("ocean"), "{e}");
    let e = error(r#"<shape type="ocean"><float name="wind_speed" value="-3"/></shape>"#);
    assert!(e.contains("wind_speed"), "{e}");
    let e = error(r#"<shape type="ocean"><string name="spectrum" value="tma"/></shape>"#);
    assert!(e.contains("spectrum") && e.contains("depth"), "{e}");
}

#[test]
fn absurd_sizes_are_errors() {
    let tree = load_str(
        r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="30000"/><integer name="height" value="30000"/></film></sensor></scene>"#,
        Path::new("big.xml"),
        &[],
    )
    .unwrap();
    let e = build_scene(&tree, &BuildOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("big.xml:1:") && e.contains("2^26"), "{e}");
    let e = error(
        r#"<shape type="ocean"><integer name="resolution" value="4096"/><integer name="tiles" value="4"/></shape>"#,
    );
    assert!(e.contains("tiles"), "{e}");
}

#[test]
fn spectra_from_files_meshes_and_blackbody() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let text = scene(
        r#"<shape type="ply"><string name="filename" value="meshes/cube_ascii.ply"/>
<bsdf type="diffuse"><spectrum name="reflectance" filename="scenes/parts/deeper/flat.spd"/></bsdf></shape>
<shape type="obj"><string name="filename" value="meshes/cube.obj"/>
<emitter type="area"><spectrum name="radiance" type="blackbody"><float name="temperature" value="3000"/></spectrum></emitter></shape>"#,
    );
    let tree = load_str(&text, &dir.join("inline.xml"), &[]).unwrap();
    let s = build_scene(&tree, &BuildOptions::default()).unwrap();
    let Bsdf::Diffuse {
        reflectance: Texture::Constant(Spectrum::Table(t)),
    } = &s.scene.bsdfs[0]
    else {
        panic!("{:?}", s.scene.bsdfs[0])
    };
    assert_eq!(t.eval(550.0), 0.5);
    assert_eq!(
        t.eval(800.0),
        0.0,
        "tabulated spectra are 0 outside their range"
    );
    assert!(
        matches!(&s.scene.lights[0], Light::Area { radiance: Spectrum::Blackbody { temperature, .. }, .. } if *temperature == 3000.0)
    );
    assert_eq!(s.scene.shapes.len(), 2);
}

fn sensor(body: &str) -> Result<LoadedScene, XmlError> {
    let text = format!(r#"<scene version="3.0.0">{body}<shape type="sphere"/></scene>"#);
    let tree = load_str(&text, Path::new("test.xml"), &[])?;
    build_scene(&tree, &BuildOptions::default())
}

#[test]
fn thinlens_and_orthographic_sensors() {
    use turbid_render::camera::Projection;
    let s = sensor(
        r#"<sensor type="thinlens"><float name="aperture_radius" value="0.2"/><float name="focus_distance" value="5.9"/><float name="fov" value="30"/></sensor>"#,
    )
    .unwrap();
    match s.settings.camera.projection {
        Projection::ThinLens {
            aperture_radius,
            focus_distance,
            ..
        } => {
            assert_eq!((aperture_radius, focus_distance), (0.2, 5.9));
        }
        p => panic!("{p:?}"),
    }
    // focus_distance defaults to far_clip, as in Mitsuba's ProjectiveCamera.
    let s = sensor(r#"<sensor type="thinlens"><float name="aperture_radius" value="0.1"/><float name="far_clip" value="50"/></sensor>"#).unwrap();
    assert!(
        matches!(s.settings.camera.projection, Projection::ThinLens { focus_distance, .. } if focus_distance == 50.0)
    );
    // A perspective camera reads (and ignores) focus_distance like Mitsuba's.
    let s =
        sensor(r#"<sensor type="perspective"><float name="focus_distance" value="3"/></sensor>"#)
            .unwrap();
    assert!(matches!(
        s.settings.camera.projection,
        Projection::Perspective { .. }
    ));
    let s = sensor(r#"<sensor type="orthographic"><transform name="to_world"><scale x="2" y="2"/></transform><film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="20"/></film></sensor>"#).unwrap();
    assert!(
        matches!(s.settings.camera.projection, Projection::Orthographic { half_extent } if half_extent == glam::Vec2::new(1.0, 0.5))
    );
    // Mitsuba turns a zero aperture into ε: a pinhole.
    let s = sensor(r#"<sensor type="thinlens"><float name="aperture_radius" value="0"/></sensor>"#)
        .unwrap();
    assert!(matches!(
        s.settings.camera.projection,
        Projection::Perspective { .. }
    ));
    let e = sensor(r#"<sensor type="thinlens"/>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("thinlens 'aperture_radius'"), "{e}");
    let e =
        sensor(r#"<sensor type="thinlens"><float name="aperture_radius" value="-1"/></sensor>"#)
            .unwrap_err()
            .to_string();
    assert!(
        e.contains("'aperture_radius'") && e.contains("positive"),
        "{e}"
    );
    let e = sensor(r#"<sensor type="orthographic"><float name="fov" value="30"/></sensor>"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("orthographic 'fov'") && e.contains("unknown parameter"),
        "{e}"
    );
}

#[test]
fn cylinder_shape_and_area_light() {
    use turbid_render::shape::Geometry;
    let s = build(
        r#"<shape type="cylinder"><point name="p0" value="0, 0, -1"/><point name="p1" value="0, 0, 1"/><float name="radius" value="0.5"/><boolean name="flip_normals" value="true"/><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>"#,
    )
    .unwrap();
    let shape = &s.scene.shapes[0];
    assert!(matches!(&shape.geometry, Geometry::Cylinder(c) if c.flip_normals));
    assert!((shape.area() - 2.0 * std::f32::consts::PI).abs() < 1e-4);
    assert_eq!(shape.light, Some(0));
    let e = error(r#"<shape type="cylinder"><float name="radius" value="0"/></shape>"#);
    assert!(e.contains("cylinder 'radius'"), "{e}");
    let e = error(r#"<shape type="cylinder"><point name="p1" value="0, 0, 0"/></shape>"#);
    assert!(e.contains("cylinder 'p1'"), "{e}");
    let e = error(
        r#"<shape type="cylinder"><transform name="to_world"><scale x="2"/></transform></shape>"#,
    );
    assert!(
        e.contains("cylinder 'to_world'") && e.contains("circular"),
        "{e}"
    );
}

#[test]
fn mitsuba_samplers_map_with_mitsubas_sample_counts() {
    use turbid_render::render::SamplerSpec;
    let spp_of = |plugin: &str, extra: &str| {
        let s = sensor(&format!(
            r#"<sensor type="perspective"><sampler type="{plugin}"><integer name="sample_count" value="5"/><integer name="seed" value="3"/>{extra}</sampler></sensor>"#
        ))
        .unwrap();
        match s.settings.sampler {
            SamplerSpec::Independent { spp, seed } => ("independent", spp, seed),
            SamplerSpec::ZSobol { spp, seed } => ("zsobol", spp, seed),
        }
    };
    assert_eq!(spp_of("independent", ""), ("independent", 5, 3));
    assert_eq!(
        spp_of("stratified", r#"<boolean name="jitter" value="false"/>"#),
        ("zsobol", 9, 3)
    );
    assert_eq!(spp_of("multijitter", ""), ("zsobol", 5, 3));
    assert_eq!(
        spp_of("orthogonal", r#"<integer name="strength" value="2"/>"#),
        ("zsobol", 9, 3)
    );
    assert_eq!(spp_of("ldsampler", ""), ("zsobol", 16, 3));
    let e = sensor(r#"<sensor type="perspective"><sampler type="ldsampler"><boolean name="jitter" value="true"/></sampler></sensor>"#).unwrap_err().to_string();
    assert!(
        e.contains("ldsampler 'jitter'") && e.contains("unknown parameter"),
        "{e}"
    );
    let e = sensor(r#"<sensor type="perspective"><sampler type="sobol"/></sensor>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown sampler plugin \"sobol\""), "{e}");
}

#[test]
fn reconstruction_filters() {
    use turbid_render::film::Filter;
    let filter = |body: &str| {
        sensor(&format!(
            r#"<sensor type="perspective"><film type="hdrfilm">{body}</film></sensor>"#
        ))
        .map(|s| s.settings.film.filter)
    };
    assert_eq!(filter("").unwrap(), Filter::Gaussian { stddev: 0.5 });
    assert_eq!(
        filter(r#"<rfilter type="box"/>"#).unwrap(),
        Filter::Box { radius: 0.5 }
    );
    assert_eq!(
        filter(r#"<rfilter type="mitchell"/>"#).unwrap(),
        Filter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0
        }
    );
    assert_eq!(
        filter(r#"<rfilter type="mitchell"><float name="B" value="0.25"/><float name="C" value="0.5"/></rfilter>"#).unwrap(),
        Filter::Mitchell { b: 0.25, c: 0.5 }
    );
    assert_eq!(
        filter(r#"<rfilter type="catmullrom"/>"#).unwrap(),
        Filter::CatmullRom
    );
    assert_eq!(
        filter(r#"<rfilter type="lanczos"/>"#).unwrap(),
        Filter::Lanczos { lobes: 3 }
    );
    assert_eq!(
        filter(r#"<rfilter type="lanczos"><integer name="lobes" value="4"/></rfilter>"#).unwrap(),
        Filter::Lanczos { lobes: 4 }
    );
    let e = filter(r#"<rfilter type="lanczos"><integer name="lobes" value="0"/></rfilter>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lanczos 'lobes'"), "{e}");
    let e = filter(r#"<rfilter type="gaussian"><float name="stddev" value="10"/></rfilter>"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("gaussian 'stddev'") && e.contains("at most 31.5"),
        "{e}"
    );
    let e = filter(r#"<rfilter type="catmullrom"><float name="radius" value="3"/></rfilter>"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("catmullrom 'radius'") && e.contains("unknown parameter"),
        "{e}"
    );
    let e = filter(r#"<rfilter type="sinc"/>"#).unwrap_err().to_string();
    assert!(e.contains("unknown rfilter plugin \"sinc\""), "{e}");
}

#[test]
fn shapegroups_and_instances() {
    // The instance may come before its group's declaration (forward reference).
    let s = build(
        r#"<shape type="instance"><ref id="pair"/><transform name="to_world"><translate x="5"/></transform></shape>
<shape type="shapegroup" id="pair">
  <shape type="sphere"><float name="radius" value="0.5"/><bsdf type="diffuse"/></shape>
  <shape type="cube"><bsdf type="conductor"/></shape>
</shape>
<shape type="instance"><ref id="pair"/></shape>"#,
    )
    .unwrap();
    let scene = &s.scene;
    assert_eq!(scene.shapes.len(), 2, "members are built once");
    assert_eq!(scene.instances.len(), 2);
    assert_eq!(
        scene.instances[0].to_world.point(glam::Vec3::ZERO),
        glam::Vec3::new(5.0, 0.0, 0.0)
    );
    // A ray along x hits the untranslated copy's cube (x = −1), then the translated one's.
    let ray = turbid_render::geometry::Ray::new(glam::Vec3::new(-10.0, 0.0, 0.0), glam::Vec3::X);
    let hit = scene.intersect(&ray).unwrap();
    assert!((hit.t - 9.0).abs() < 1e-4 && hit.instance == 1, "{hit:?}");
    let ray = turbid_render::geometry::Ray::new(glam::Vec3::new(5.0, 0.0, 10.0), -glam::Vec3::Z);
    let hit = scene.intersect(&ray).unwrap();
    assert!((hit.t - 9.0).abs() < 1e-4 && hit.instance == 0, "{hit:?}");
    let e = error(
        r#"<shape type="shapegroup" id="g"><shape type="sphere"><emitter type="area"/></shape></shape>"#,
    );
    assert!(e.contains("emitter") && e.contains("shapegroup"), "{e}");
    let e = error(r#"<shape type="shapegroup" id="g"/>"#);
    assert!(e.contains("at least one shape"), "{e}");
    let e = error(r#"<shape type="instance"/>"#);
    assert!(e.contains("needs a <ref> to a shapegroup"), "{e}");
    let e = error(r#"<bsdf type="diffuse" id="b"/><shape type="instance"><ref id="b"/></shape>"#);
    assert!(e.contains("exactly one <ref> to a shapegroup"), "{e}");
    let e = error(
        r#"<shape type="shapegroup" id="a"><shape type="shapegroup" id="b"><shape type="cube"/></shape></shape>"#,
    );
    assert!(e.contains("cannot be nested"), "{e}");
}

#[test]
fn merge_builds_its_shapes_as_if_declared_in_the_scene() {
    let merged = build(
        r#"<bsdf type="diffuse" id="w"/>
<shape type="merge">
  <shape type="rectangle"><ref id="w"/></shape>
  <shape type="merge"><shape type="cube"><ref id="w"/><transform name="to_world"><translate x="3"/></transform></shape></shape>
  <shape type="sphere"><ref id="w"/><transform name="to_world"><translate x="-3"/></transform></shape>
  <shape type="rectangle"><emitter type="area"/><transform name="to_world"><translate z="2"/></transform></shape>
</shape>"#,
    )
    .unwrap();
    let plain = build(
        r#"<bsdf type="diffuse" id="w"/>
<shape type="rectangle"><ref id="w"/></shape>
<shape type="cube"><ref id="w"/><transform name="to_world"><translate x="3"/></transform></shape>
<shape type="sphere"><ref id="w"/><transform name="to_world"><translate x="-3"/></transform></shape>
<shape type="rectangle"><emitter type="area"/><transform name="to_world"><translate z="2"/></transform></shape>"#,
    )
    .unwrap();
    assert_eq!(merged.scene.shapes.len(), 4);
    assert_eq!(
        merged.scene.primitive_count(),
        plain.scene.primitive_count()
    );
    assert_eq!(merged.scene.lights.len(), 1, "the emitter stays an emitter");
    for (o, d) in [
        (glam::Vec3::new(3.0, 0.0, 10.0), -glam::Vec3::Z),
        (glam::Vec3::new(-3.0, 0.0, 10.0), -glam::Vec3::Z),
        (glam::Vec3::new(0.0, 0.0, -10.0), glam::Vec3::Z),
    ] {
        let ray = turbid_render::geometry::Ray::new(o, d);
        let (a, b) = (merged.scene.intersect(&ray), plain.scene.intersect(&ray));
        assert_eq!(a.map(|h| (h.t, h.shape)), b.map(|h| (h.t, h.shape)));
    }
    let e = error(r#"<shape type="merge"/>"#);
    assert!(e.contains("at least one shape"), "{e}");
    let e = error(r#"<shape type="merge"><bsdf type="diffuse"/></shape>"#);
    assert!(
        e.contains("a merge holds shapes, not a <bsdf>") && e.contains("test.xml:"),
        "{e}"
    );
    let e =
        error(r#"<shape type="merge"><float name="scale" value="2"/><shape type="cube"/></shape>"#);
    assert!(
        e.contains("'scale'") && e.contains("unknown parameter"),
        "{e}"
    );
    let e = error(
        r#"<shape type="shapegroup" id="g"><shape type="merge"><shape type="cube"/></shape></shape>"#,
    );
    assert!(e.contains("cannot be inside a shapegroup"), "{e}");
}

/// Every Mitsuba comparison scene in `tests/scenes/` (what `bench/mitsuba/run.sh` renders)
/// builds without warnings, and the rough-gold bunny scene of the speed target holds a rough
/// conductor mesh.
#[test]
fn comparison_scenes_build() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/scenes");
    let mut scenes = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "xml") {
            let loaded = turbid_scene::build::load_scene(&path, &[], &BuildOptions::default())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(loaded.warnings.is_empty(), "{}", path.display());
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            scenes.push((name, loaded));
        }
    }
    let find = |want: &str| {
        scenes
            .iter()
            .find(|(n, _)| n == want)
            .map(|(_, s)| s)
            .unwrap_or_else(|| panic!("{want}.xml is missing"))
    };
    for want in ["cbox", "bunny", "glass", "metal"] {
        find(want);
    }
    let rough = &find("roughgold").scene;
    let mesh_bsdfs: Vec<&Bsdf> = rough
        .shapes
        .iter()
        .filter(|s| s.primitive_count() > 1000)
        .map(|s| &rough.bsdfs[s.bsdf as usize])
        .collect();
    assert_eq!(mesh_bsdfs.len(), 1, "one bunny");
    assert!(
        matches!(mesh_bsdfs[0], Bsdf::RoughConductor(_)),
        "{:?}",
        mesh_bsdfs[0]
    );
}
