//! End-to-end tests of `turbid render`: determinism across thread counts, output formats, and
//! errors that name file, line and parameter.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn turbid(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_turbid"))
        .args(args)
        .output()
        .expect("turbid runs")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("turbid-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn write_scene(name: &str, body: &str) -> PathBuf {
    let p = tmp(name);
    let text = format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
    </sensor>
{body}
</scene>
"#
    );
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn one_and_two_threads_give_identical_exrs() {
    let scene = repo().join("tests/scenes/cbox.xml");
    let (a, b) = (tmp("t1.exr"), tmp("t2.exr"));
    for (out, t) in [(&a, "1"), (&b, "2")] {
        let o = turbid(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-D",
            "res=160",
            "--spp",
            "8",
            "--threads",
            t,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (x, y) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(x.len() > 1000);
    assert_eq!(x, y, "EXRs differ between 1 and 2 threads");
}

#[test]
fn writes_png_and_reports_a_summary() {
    let scene = write_scene(
        "ok.xml",
        r#"<shape type="sphere"/><emitter type="constant"/>"#,
    );
    let out = tmp("ok.png");
    let o = turbid(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--exposure",
        "-1",
        "--spp",
        "256",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("16×12 px") && stdout.contains("samples/s"),
        "{stdout}"
    );
    let img = image::open(&out).unwrap().into_rgb8();
    assert_eq!(img.dimensions(), (16, 12));
    // The background is the constant emitter: white (1, 1, 1) at −1 EV → sRGB(0.5) ≈ 188.
    let corner = img.get_pixel(0, 0).0;
    assert!(
        corner.iter().all(|&c| (184..=192).contains(&c)),
        "{corner:?}"
    );
}

fn assert_error(o: &Output, needles: &[&str]) {
    assert!(!o.status.success(), "expected failure");
    let err = String::from_utf8_lossy(&o.stderr);
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}: {err}");
    }
}

#[test]
fn bad_parameters_name_file_line_and_parameter() {
    let scene = write_scene(
        "neg.xml",
        r#"<shape type="sphere">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, -0.1, 0.2"/></bsdf>
    </shape>"#,
    );
    let o = turbid(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        tmp("neg.exr").to_str().unwrap(),
    ]);
    assert_error(&o, &["neg.xml:9:", "reflectance", "negative"]);

    let scene = write_scene(
        "unknown.xml",
        r#"<shape type="sphere"><float name="radius" value="1"/><float name="radiuss" value="2"/></shape>"#,
    );
    let o = turbid(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        tmp("u.exr").to_str().unwrap(),
    ]);
    assert_error(&o, &["unknown.xml:8:", "radiuss"]);
    let o = turbid(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        tmp("u.exr").to_str().unwrap(),
        "--lenient",
        "--quiet",
    ]);
    assert!(o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("warning"),
        "lenient mode warns"
    );

    let scene = write_scene(
        "plugin.xml",
        r#"<shape type="sphere"><bsdf type="velvet"/></shape>"#,
    );
    assert_error(
        &turbid(&["render", scene.to_str().unwrap()]),
        &["plugin.xml:8:", "velvet"],
    );

    let scene = write_scene(
        "mesh.xml",
        r#"<shape type="obj"><string name="filename" value="nowhere.obj"/></shape>"#,
    );
    assert_error(
        &turbid(&["render", scene.to_str().unwrap()]),
        &["mesh.xml:8:", "nowhere.obj"],
    );

    let scene = write_scene(
        "nan.xml",
        r#"<shape type="sphere"><float name="radius" value="nan"/></shape>"#,
    );
    assert_error(
        &turbid(&["render", scene.to_str().unwrap()]),
        &["nan.xml:8:", "radius"],
    );
}

#[test]
fn malformed_xml_and_bad_arguments() {
    let p = tmp("broken.xml");
    std::fs::write(
        &p,
        "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n</scene>\n",
    )
    .unwrap();
    assert_error(&turbid(&["render", p.to_str().unwrap()]), &["broken.xml:"]);
    assert_error(
        &turbid(&["render", "does-not-exist.xml"]),
        &["does-not-exist.xml"],
    );
    let scene = write_scene("args.xml", "");
    assert_error(
        &turbid(&["render", scene.to_str().unwrap(), "-o", "x.tiff"]),
        &[".exr or .png"],
    );
    assert_error(
        &turbid(&["render", scene.to_str().unwrap(), "--spp", "0"]),
        &["--spp"],
    );
    assert_error(
        &turbid(&["render", scene.to_str().unwrap(), "-D", "novalue"]),
        &["NAME=VALUE"],
    );
}

#[test]
fn help_explains_the_commands() {
    let o = turbid(&["--help"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("render") && s.contains("mie"), "{s}");
    let o = turbid(&["render", "--help"]);
    let s = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "--spp",
        "--seed",
        "--threads",
        "-D",
        "--exposure",
        "--lenient",
    ] {
        assert!(s.contains(flag), "render --help lacks {flag}");
    }
}
