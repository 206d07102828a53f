//! `turbid waves`: synthesize a wind-driven ocean patch, print its realised statistics next to
//! theory (significant wave height, peak period, slope variances, Cox & Munk), and write it as
//! an OBJ / PLY mesh and optionally a 16-bit PNG height map. The physics is in `turbid-ocean`;
//! this file parses, prints and writes. See docs/ocean.md.

use anyhow::{bail, Context, Result};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use turbid_ocean::{
    cox_munk, u12_5, DirectionalSpectrum, Mesh, OceanPatch, PatchParams, SeaState, Spectrum,
    Spreading,
};

/// Arguments of `turbid waves`.
#[derive(clap::Args, Debug)]
pub struct WavesArgs {
    /// Wind speed at 10 m, m/s.
    #[arg(long, default_value_t = 10.0)]
    wind: f64,
    /// Direction the wind blows toward, degrees from +x toward +z (y is up).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    direction: f64,
    /// Side of the square periodic patch, m.
    #[arg(long, default_value_t = 200.0)]
    size: f64,
    /// Grid points per side (even; powers of two are fastest).
    #[arg(long, default_value_t = 512)]
    resolution: usize,
    /// Time, s.
    #[arg(long, default_value_t = 0.0)]
    time: f64,
    /// Frequency spectrum: pierson-moskowitz (pm), jonswap, tma, phillips, elfouhaily.
    #[arg(long, default_value = "pierson-moskowitz")]
    spectrum: String,
    /// Fetch, m (jonswap, tma; elfouhaily is fully developed without it).
    #[arg(long)]
    fetch: Option<f64>,
    /// JONSWAP peak enhancement γ.
    #[arg(long, default_value_t = 3.3)]
    gamma: f64,
    /// Water depth, m (dispersion ω² = g k tanh kh; makes jonswap a TMA spectrum).
    #[arg(long)]
    depth: Option<f64>,
    /// Directional spreading: mitsuyasu, hasselmann, donelan-banner, cos2s.
    #[arg(long, default_value = "mitsuyasu")]
    spreading: String,
    /// Exponent s of the fixed cos²ˢ(θ/2) spreading.
    #[arg(long, default_value_t = 4.0)]
    spreading_s: f64,
    /// Choppiness λ of the horizontal displacement (0: heights only, ~1: sharp crests).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    choppiness: f64,
    /// Seed of the random wave amplitudes.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Loop period of the animation, s (frequencies are rounded to multiples of 2π/T).
    #[arg(long)]
    loop_period: Option<f64>,
    /// Tile the periodic patch tiles × tiles times in the mesh.
    #[arg(long, default_value_t = 1)]
    tiles: usize,
    /// Output mesh, .ply (binary) or .obj.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Write the height field as a 16-bit grey PNG (min..max of the heights → 0..65535).
    #[arg(long)]
    heightmap: Option<PathBuf>,
    /// Print JSON (keys hs_m, peak_period_s, slope_variance_upwind, slope_variance_crosswind,
    /// unresolved_slope_variance, ...).
    #[arg(long)]
    json: bool,
}

fn spectrum_of(a: &WavesArgs) -> Result<Spectrum> {
    Spectrum::from_sea_state(&SeaState {
        spectrum: &a.spectrum,
        wind_speed: a.wind,
        fetch: a.fetch,
        depth: a.depth,
        gamma: a.gamma,
    })
    .map_err(|e| anyhow::anyhow!("--spectrum: {e}"))
}

fn spreading_of(a: &WavesArgs) -> Result<Spreading> {
    Spreading::from_name(&a.spreading, a.spreading_s)
        .map_err(|e| anyhow::anyhow!("--spreading: {e}"))
}

fn write_heightmap(patch: &OceanPatch, path: &std::path::Path) -> Result<(f32, f32)> {
    let n = patch.params().resolution as u32;
    let h = &patch.fields().height;
    let (lo, hi) = h
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let scale = if hi > lo { 65535.0 / (hi - lo) } else { 0.0 };
    let data: Vec<u16> = h
        .iter()
        .map(|&v| ((v - lo) * scale).round() as u16)
        .collect();
    let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(n, n, data)
        .context("height map buffer")?;
    img.save(path)
        .with_context(|| format!("writing {}", path.display()))?;
    Ok((lo, hi))
}

/// Runs `turbid waves`.
pub fn run(a: WavesArgs) -> Result<()> {
    if !(a.wind > 0.0) || !(a.size > 0.0) {
        bail!("--wind and --size must be positive");
    }
    if a.resolution < 4 || !a.resolution.is_multiple_of(2) {
        bail!("--resolution must be even and at least 4");
    }
    let spectrum = spectrum_of(&a)?;
    let mut sea = DirectionalSpectrum::new(spectrum, spreading_of(&a)?, a.direction.to_radians());
    if let Some(d) = a.depth {
        sea.depth = d;
    }
    let params = PatchParams {
        size: a.size,
        resolution: a.resolution,
        choppiness: a.choppiness,
        seed: a.seed,
        loop_period: a.loop_period,
    };
    let t0 = Instant::now();
    let mut patch = OceanPatch::new(sea, params);
    patch.update(a.time);
    let synth_s = t0.elapsed().as_secs_f64();
    let st = patch.stats();
    let cm = cox_munk(u12_5(a.wind));
    let (su, sc) = (st.slope_variance, st.unresolved_slope_variance);
    let total = su.total() + sc.total();
    let hs_theory = spectrum.significant_wave_height();
    let tp_theory = std::f64::consts::TAU / spectrum.peak_omega();

    let mut mesh_info = None;
    if let Some(path) = &a.output {
        let mesh = Mesh::from_patch(&patch, a.tiles);
        mesh.write_file(path)
            .with_context(|| format!("writing {}", path.display()))?;
        mesh_info = Some((
            path.display().to_string(),
            mesh.positions.len(),
            mesh.indices.len(),
        ));
    }
    let range = match &a.heightmap {
        Some(p) => Some(write_heightmap(&patch, p)?),
        None => None,
    };

    if a.json {
        let v = json!({
            "hs_m": st.hs,
            "peak_period_s": st.peak_period,
            "slope_variance_upwind": su.upwind,
            "slope_variance_crosswind": su.crosswind,
            "unresolved_slope_variance": sc.total(),
            "unresolved_slope_variance_upwind": sc.upwind,
            "unresolved_slope_variance_crosswind": sc.crosswind,
            "total_slope_variance": total,
            "cox_munk_slope_variance_upwind": cm.upwind,
            "cox_munk_slope_variance_crosswind": cm.crosswind,
            "hs_spectrum_m": hs_theory,
            "hs_grid_expected_m": 4.0 * st.expected_height_variance.sqrt(),
            "peak_period_spectrum_s": tp_theory,
            "folded_fraction": st.folded_fraction,
            "nyquist_wavenumber_rad_per_m": patch.nyquist_wavenumber(),
            "synthesis_s": synth_s,
            "mesh": mesh_info.as_ref().map(|(p, v, t)| json!({"path": p, "vertices": v, "triangles": t})),
            "heightmap_range_m": range.map(|(lo, hi)| [lo, hi]),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "ocean patch {} m × {} m, {}², U10 {} m/s toward {}°, t = {} s ({:.0} ms)",
        a.size,
        a.size,
        a.resolution,
        a.wind,
        a.direction,
        a.time,
        synth_s * 1e3
    );
    println!(
        "significant wave height  {:.3} m   (spectrum 4√m₀ {:.3} m, on this grid {:.3} m)",
        st.hs,
        hs_theory,
        4.0 * st.expected_height_variance.sqrt()
    );
    println!(
        "peak period              {:.2} s   (spectrum {:.2} s)",
        st.peak_period, tp_theory
    );
    println!(
        "slope variance resolved  upwind {:.5}  crosswind {:.5}",
        su.upwind, su.crosswind
    );
    println!("slope variance unresolved upwind {:.5}  crosswind {:.5}  (k > {:.2} rad/m, Elfouhaily 1997)", sc.upwind, sc.crosswind, patch.nyquist_wavenumber());
    println!(
        "slope variance total     {:.5}   (Cox & Munk 1954: {:.5}, upwind {:.5}, crosswind {:.5})",
        total,
        cm.total(),
        cm.upwind,
        cm.crosswind
    );
    println!(
        "folded (J < 0)           {:.3} %",
        100.0 * st.folded_fraction
    );
    if let Some((p, v, t)) = mesh_info {
        println!("wrote {p}: {v} vertices, {t} triangles");
    }
    if let (Some(p), Some((lo, hi))) = (&a.heightmap, range) {
        println!("wrote {}: heights {lo:.3} .. {hi:.3} m", p.display());
    }
    Ok(())
}
