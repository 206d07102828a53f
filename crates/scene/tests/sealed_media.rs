//! The volpath comparison scenes (`tests/scenes/media-*.xml`): the media of the dielectric
//! cubes are sealed (`turbid_render::medium::sealed`) and those behind null boundaries are not,
//! and media-cube renders bit for bit the same with and without the sealed-medium shortcut,
//! with spectral MIS and with the hero wavelength alone.

use std::path::PathBuf;
use turbid_render::film::FilmSpec;
use turbid_render::integrator::Integrator;
use turbid_render::render::render;
use turbid_scene::build::{load_scene, BuildOptions, LoadedScene};

fn load(name: &str) -> LoadedScene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/scenes")
        .join(name);
    load_scene(&path, &[], &BuildOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn dielectric_cubes_seal_their_media_and_null_boxes_do_not() {
    for (name, sealed) in [
        ("media-cube.xml", true),
        ("media-cube-spectrum.xml", true),
        // Null boundaries; media-inside's sensor and light are in its medium as well.
        ("media-smoke.xml", false),
        ("media-inside.xml", false),
    ] {
        let s = load(name);
        assert_eq!(s.scene.media.len(), 1, "{name}");
        assert_eq!(s.scene.is_sealed(0), sealed, "{name}");
    }
}

#[test]
fn media_cube_renders_the_same_bits_without_the_shortcut() {
    let mut s = load("media-cube.xml");
    s.settings.film = FilmSpec::new(24, 24, s.settings.film.filter);
    s.settings.camera.film_size = s.settings.film.size;
    s.settings.sampler = s.settings.sampler.with_spp(4);
    let mut unsealed = s.scene.clone();
    unsealed.sealed_media.fill(false);
    for spectral_mis in [true, false] {
        let Integrator::Volpath(p) = &mut s.settings.integrator else {
            panic!("media-cube uses volpath")
        };
        p.spectral_mis = spectral_mis;
        let a = render(&s.scene, &s.settings, &|_, _| {}).0.develop();
        let b = render(&unsealed, &s.settings, &|_, _| {}).0.develop();
        assert!(a.pixels.iter().flatten().any(|&v| v > 0.0));
        let bits = |img: &turbid_render::film::Image| {
            img.pixels
                .iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert!(
            bits(&a) == bits(&b),
            "spectral_mis {spectral_mis}: the images differ"
        );
    }
}
