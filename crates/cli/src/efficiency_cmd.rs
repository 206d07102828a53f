//! `turbid efficiency`: the lecture's efficiency study. Renders a scene under several integrator
//! settings and reports, per setting, render time, variance against a reference image and
//! efficiency = 1 / (variance × time) (Veach 1997, §2.4).

use crate::render_cmd::parse_defines;
use anyhow::{bail, Context};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use turbid_render::film::Image;
use turbid_render::integrator::{Integrator, WhittedParams};
use turbid_render::render::{render, RenderSettings};
use turbid_scene::build::{load_scene, BuildOptions};

/// Arguments of `turbid efficiency`.
#[derive(Args, Debug)]
pub struct EfficiencyArgs {
    /// The Mitsuba 3 XML scene file.
    pub scene: PathBuf,
    /// One setting per occurrence, as comma-separated key=value pairs over the scene's
    /// integrator: `integrator` (whitted, path, direct), `max_depth`, `split_depth`, `rr`
    /// (true/false) and `spp`. Example: `--variant split_depth=1,rr=true,spp=10`.
    #[arg(long = "variant", required = true)]
    pub variants: Vec<String>,
    /// Samples per pixel of the variants that do not set `spp`.
    #[arg(long, default_value_t = 10)]
    pub spp: u32,
    /// Reference image (EXR). Without it, the first variant is rendered at `--reference-spp`
    /// (with another seed) and used as the reference.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Samples per pixel of the computed reference.
    #[arg(long, default_value_t = 1000)]
    pub reference_spp: u32,
    /// Write the computed reference to this EXR file.
    #[arg(long)]
    pub save_reference: Option<PathBuf>,
    /// Set a scene variable (`-D name=value`).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    pub define: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(short = 't', long)]
    pub threads: Option<usize>,
}

/// Applies a variant's `key=value` pairs to the scene's settings.
fn apply_variant(
    base: &RenderSettings,
    spec: &str,
    default_spp: u32,
) -> anyhow::Result<RenderSettings> {
    let mut s = base.clone();
    let mut spp = default_spp;
    let mut whitted = match base.integrator {
        Integrator::Whitted(p) => p,
        _ => WhittedParams {
            max_depth: 10,
            split_depth: 1,
            rr: true,
        },
    };
    let mut path_depth = match base.integrator {
        Integrator::Path { max_depth, .. } => max_depth,
        _ => u32::MAX,
    };
    let mut kind = match base.integrator {
        Integrator::Path { .. } => "path",
        Integrator::Direct { .. } => "direct",
        _ => "whitted",
    }
    .to_string();
    for kv in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = kv
            .split_once('=')
            .with_context(|| format!("variant \"{spec}\": \"{kv}\" is not key=value"))?;
        let int = || -> anyhow::Result<u32> {
            match v.parse::<i64>() {
                Ok(-1) => Ok(u32::MAX),
                Ok(n) if (0..i64::from(u32::MAX)).contains(&n) => Ok(n as u32),
                _ => bail!("variant \"{spec}\": {k}={v} is not a count"),
            }
        };
        match k {
            "integrator" => kind = v.to_string(),
            "max_depth" => {
                whitted.max_depth = int()?;
                path_depth = whitted.max_depth;
            }
            "split_depth" => whitted.split_depth = int()?,
            "rr" => whitted.rr = v.parse().with_context(|| format!("variant \"{spec}\": rr must be true or false"))?,
            "spp" => spp = int()?.max(1),
            _ => bail!("variant \"{spec}\": unknown key \"{k}\" (integrator, max_depth, split_depth, rr, spp)"),
        }
    }
    s.integrator = match kind.as_str() {
        "whitted" => {
            if !whitted.rr && whitted.max_depth == u32::MAX {
                bail!("variant \"{spec}\": rr=false needs a finite max_depth");
            }
            Integrator::Whitted(whitted)
        }
        "path" => Integrator::Path {
            max_depth: path_depth,
            rr_depth: 5,
            hide_emitters: false,
        },
        "direct" => Integrator::Direct {
            emitter_samples: 1,
            bsdf_samples: 1,
            hide_emitters: false,
        },
        other => bail!("variant \"{spec}\": unknown integrator \"{other}\""),
    };
    s.sampler = s.sampler.with_spp(spp);
    Ok(s)
}

/// Mean squared difference over pixels and channels.
fn variance(a: &Image, b: &Image) -> f64 {
    let n = a.pixels.len() * 3;
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| {
            (0..3)
                .map(|c| (f64::from(p[c]) - f64::from(q[c])).powi(2))
                .sum::<f64>()
        })
        .sum::<f64>()
        / n as f64
}

pub fn run(a: EfficiencyArgs) -> anyhow::Result<()> {
    let defines = parse_defines(&a.define)?;
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()?;
    let loaded = pool.install(|| load_scene(&a.scene, &defines, &BuildOptions::default()))?;
    let variants: Vec<(String, RenderSettings)> = a
        .variants
        .iter()
        .map(|v| Ok((v.clone(), apply_variant(&loaded.settings, v, a.spp)?)))
        .collect::<anyhow::Result<_>>()?;

    let reference = match &a.reference {
        Some(p) => Image::read(p)?,
        None => {
            let mut s = variants[0].1.clone();
            s.sampler = s.sampler.with_spp(a.reference_spp).with_seed(0x5eed_f4ef);
            eprintln!(
                "rendering the reference: \"{}\" at {} spp …",
                variants[0].0, a.reference_spp
            );
            let img = pool.install(|| render(&loaded.scene, &s, &|_, _| {}).0.develop());
            if let Some(out) = &a.save_reference {
                img.write(out, 0.0)?;
            }
            img
        }
    };
    let film = &loaded.settings.film.crop_size;
    if reference.width != film.x || reference.height != film.y {
        bail!(
            "the reference is {}×{}, the scene renders {}×{}",
            reference.width,
            reference.height,
            film.x,
            film.y
        );
    }

    println!(
        "{:<44} {:>6} {:>10} {:>12} {:>14} {:>10}",
        "variant", "spp", "time (s)", "variance", "1/(var·time)", "relative"
    );
    let mut first_eff = None;
    for (name, s) in &variants {
        let t = Instant::now();
        let img = pool.install(|| render(&loaded.scene, s, &|_, _| {}).0.develop());
        let secs = t.elapsed().as_secs_f64();
        let var = variance(&img, &reference);
        let eff = 1.0 / (var * secs).max(1e-300);
        let rel = eff / *first_eff.get_or_insert(eff);
        println!(
            "{name:<44} {:>6} {secs:>10.3} {var:>12.4e} {eff:>14.4e} {rel:>10.2}",
            s.sampler.spp()
        );
    }
    Ok(())
}
