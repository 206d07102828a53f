//! Spectral distributions: functions of wavelength that materials and lights are made of.

use super::cie::{d65, d65_4, LAMBDA_MAX, LAMBDA_MIN};
use super::rgb2spec::{sigmoid_polynomial, sigmoid_polynomial4, RgbToSpectrumTable};
use super::sampled::{SampledSpectrum, SampledWavelengths};
use glam::Vec4;

/// Tables up to this many entries are searched by counting, all four lanes at once (fewer
/// instructions than the grid's lookups); longer ones through their grid.
const COUNTING_SEARCH_MAX: usize = 8;
/// Tables spanning more nanometres than this are searched by bisection instead of through a
/// [`Lookup::grid`] (which holds one entry per nanometre).
const GRID_SPAN_MAX: f32 = 65_536.0;

/// Why a spectrum could not be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SpectrumError {
    /// A table needs at least one wavelength and matching value count.
    #[error("a spectrum table needs matching, non-empty wavelength and value lists")]
    EmptyTable,
    /// Wavelengths must increase strictly.
    #[error("spectrum wavelengths must increase strictly (found {0} nm after {1} nm)")]
    NotIncreasing(f32, f32),
    /// A value is NaN or infinite.
    #[error("spectrum value {0} is not a finite number")]
    NotFinite(f32),
    /// A bounded quantity (reflectance) outside [0, 1].
    #[error("RGB reflectance ({0}, {1}, {2}) must lie in [0, 1]")]
    ReflectanceOutOfRange(f32, f32, f32),
    /// A negative value where only non-negative ones make sense.
    #[error("value {0} must not be negative")]
    Negative(f32),
}

/// A piecewise-linear spectrum given at increasing wavelengths, zero outside its first and
/// last wavelength (Mitsuba 3's `irregular` spectrum and `λ:v` lists).
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    lambda: Vec<f32>,
    values: Vec<f32>,
    /// What [`Self::eval4`] reads, behind one pointer so that a table stays small in the
    /// enums (media, BSDFs) that hold spectra.
    lookup: Box<Lookup>,
}

/// The search structures of a [`PiecewiseLinear`].
#[derive(Clone, Debug, PartialEq)]
struct Lookup {
    /// (λᵢ, λᵢ₊₁, vᵢ, vᵢ₊₁) of each interval: what [`PiecewiseLinear::eval4`] reads of a lane,
    /// in one load.
    cells: Vec<[f32; 4]>,
    /// For each whole nanometre `grid_start + k`, the interval [`PiecewiseLinear::eval`] uses
    /// there: the interval of any λ in [grid_start + k, grid_start + k + 1) is this one or,
    /// where nodes lie less than 1 nm apart, a later one. Empty for short tables (searched by
    /// counting) and for tables too wide for it.
    grid: Vec<u32>,
    grid_start: f32,
}

impl PiecewiseLinear {
    /// A table of `values` at wavelengths `lambda` (nm, strictly increasing).
    pub fn new(lambda: Vec<f32>, values: Vec<f32>) -> Result<Self, SpectrumError> {
        if lambda.is_empty() || lambda.len() != values.len() {
            return Err(SpectrumError::EmptyTable);
        }
        for w in lambda.windows(2) {
            if w[1] <= w[0] {
                return Err(SpectrumError::NotIncreasing(w[1], w[0]));
            }
        }
        if let Some(&v) = values.iter().chain(&lambda).find(|v| !v.is_finite()) {
            return Err(SpectrumError::NotFinite(v));
        }
        Ok(Self::from_checked(lambda, values))
    }
    fn from_checked(lambda: Vec<f32>, values: Vec<f32>) -> Self {
        let cells = lambda
            .windows(2)
            .zip(values.windows(2))
            .map(|(l, v)| [l[0], l[1], v[0], v[1]])
            .collect();
        let n = lambda.len();
        let grid_start = lambda[0].floor();
        let span = lambda[n - 1] - grid_start;
        let grid = if n > COUNTING_SEARCH_MAX && span < GRID_SPAN_MAX {
            (0..=span as usize + 1)
                .map(|k| interval(&lambda, grid_start + k as f32) as u32)
                .collect()
        } else {
            Vec::new()
        };
        Self {
            lambda,
            values,
            lookup: Box::new(Lookup {
                cells,
                grid,
                grid_start,
            }),
        }
    }
    /// The wavelengths in nm.
    pub fn wavelengths(&self) -> &[f32] {
        &self.lambda
    }
    /// The values at [`Self::wavelengths`].
    pub fn values(&self) -> &[f32] {
        &self.values
    }
    /// Value at `lambda` nm.
    #[inline]
    pub fn eval(&self, lambda: f32) -> f32 {
        let n = self.lambda.len();
        if n == 1 {
            return if lambda == self.lambda[0] {
                self.values[0]
            } else {
                0.0
            };
        }
        if lambda < self.lambda[0] || lambda > self.lambda[n - 1] {
            return 0.0;
        }
        let i = interval(&self.lambda, lambda);
        let t = (lambda - self.lambda[i]) / (self.lambda[i + 1] - self.lambda[i]);
        self.values[i] * (1.0 - t) + self.values[i + 1] * t
    }
    /// [`Self::eval`] at four wavelengths (nm), with the same values.
    #[inline]
    pub fn eval4(&self, lambda: [f32; 4]) -> [f32; 4] {
        let n = self.lambda.len();
        if n == 1 {
            return lambda.map(|l| self.eval(l));
        }
        let l4 = Vec4::from_array(lambda);
        // `eval`'s interval: by counting (short tables), by bisection (tables too wide for a
        // grid) or from the grid. Lanes outside the table (NaN too) find a clamped interval
        // and are masked out below.
        let i = if n <= COUNTING_SEARCH_MAX {
            // The number of nodes ≤ λ, clamped, as `interval`.
            let mut count = Vec4::ZERO;
            for &t in &self.lambda {
                count += Vec4::select(Vec4::splat(t).cmple(l4), Vec4::ONE, Vec4::ZERO);
            }
            let i = count.clamp(Vec4::ONE, Vec4::splat((n - 1) as f32)) - Vec4::ONE;
            super::cie::lane_indices(i)
        } else if self.lookup.grid.is_empty() {
            lambda.map(|l| interval(&self.lambda, l))
        } else {
            let Lookup {
                grid, grid_start, ..
            } = &*self.lookup;
            let last = (grid.len() - 1) as f32;
            let k = (l4 - Vec4::splat(*grid_start))
                .max(Vec4::ZERO)
                .min(Vec4::splat(last))
                .floor();
            let k = super::cie::lane_indices(k);
            // The grid's entry at ⌊λ⌋, then on past nodes ≤ λ (only where nodes are less
            // than 1 nm apart).
            std::array::from_fn(|j| {
                let mut i = grid[k[j]] as usize;
                while i + 2 < n && self.lambda[i + 1] <= lambda[j] {
                    i += 1;
                }
                i
            })
        };
        // Lanes' cells as columns, transposed to rows (λᵢ, λᵢ₊₁, vᵢ, vᵢ₊₁) of four lanes.
        let c = glam::Mat4::from_cols_array_2d(&i.map(|i| self.lookup.cells[i])).transpose();
        let (l0, l1, v0, v1) = (c.x_axis, c.y_axis, c.z_axis, c.w_axis);
        let t = (l4 - l0) / (l1 - l0);
        let v = v0 * (Vec4::ONE - t) + v1 * t;
        let outside =
            l4.cmplt(Vec4::splat(self.lambda[0])) | l4.cmpgt(Vec4::splat(self.lambda[n - 1]));
        Vec4::select(outside, Vec4::ZERO, v).to_array()
    }
    /// Largest value in the table.
    pub fn max_value(&self) -> f32 {
        self.values
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

/// The interval of `lambda` (sorted, at least two nodes) that holds `l`: the last one that
/// starts at or before `l`, clamped to the first and last.
#[inline]
fn interval(lambda: &[f32], l: f32) -> usize {
    lambda
        .partition_point(|&t| t <= l)
        .clamp(1, lambda.len() - 1)
        - 1
}

/// Spectral radiance of a black body (Planck's law) at `lambda` nm and temperature `t` K,
/// in W·m⁻²·sr⁻¹·nm⁻¹.
#[inline]
pub fn blackbody(lambda: f32, t: f32) -> f32 {
    if t <= 0.0 {
        return 0.0;
    }
    const C: f64 = 299_792_458.0; // speed of light, m/s
    const H: f64 = 6.626_070_15e-34; // Planck constant, J·s
    const KB: f64 = 1.380_649e-23; // Boltzmann constant, J/K
    let l = lambda as f64 * 1e-9;
    // Planck 1901: B(λ, T) = 2hc² / λ⁵ / (exp(hc / (λ k T)) − 1), per metre; ×1e-9 per nm.
    let b = 2.0 * H * C * C / (l.powi(5) * ((H * C / (l * KB * t as f64)).exp_m1()));
    (b * 1e-9) as f32
}

/// A spectral distribution: what a reflectance, an index, an emission or a coefficient is.
///
/// RGB values become spectra by the Jakob–Hanika (2019) sigmoid-polynomial upsampling, in the
/// three ways Mitsuba 3 and pbrt-v4 use it: bounded (reflectances in [0, 1]), unbounded (any
/// non-negative value, e.g. a scattering coefficient) and illuminant (unbounded times D65, so
/// that an RGB emitter lands on the film as that RGB).
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Constant(f32),
    /// A piecewise-linear table, zero outside its range.
    Table(PiecewiseLinear),
    /// Planck's law at `temperature` K times `scale`, zero outside 360–830 nm (as Mitsuba 3).
    Blackbody { temperature: f32, scale: f32 },
    /// CIE D65 normalised to luminance 1, times `scale` (a plain number on an emitter).
    D65 { scale: f32 },
    /// A bounded RGB reflectance: S(c₀λ² + c₁λ + c₂).
    RgbAlbedo { coeffs: [f32; 3] },
    /// An unbounded RGB value: `scale` · S(c₀λ² + c₁λ + c₂).
    RgbUnbounded { coeffs: [f32; 3], scale: f32 },
    /// An RGB illuminant: `scale` · S(c₀λ² + c₁λ + c₂) · D65(λ).
    RgbIlluminant { coeffs: [f32; 3], scale: f32 },
}

fn check_rgb(rgb: [f32; 3]) -> Result<(), SpectrumError> {
    for &c in &rgb {
        if !c.is_finite() {
            return Err(SpectrumError::NotFinite(c));
        }
        if c < 0.0 {
            return Err(SpectrumError::Negative(c));
        }
    }
    Ok(())
}

/// Splits an unbounded colour into a scale and a colour with maximum ½, as Mitsuba 3 does, so
/// that the fit stays away from the saturated edges of the table; returns the coefficients of
/// the normalised colour and the scale.
pub fn unbounded_coeffs(rgb: [f32; 3]) -> ([f32; 3], f32) {
    let m = rgb[0].max(rgb[1]).max(rgb[2]);
    let scale = 2.0 * m;
    let c = if scale > 0.0 {
        rgb.map(|v| v / scale)
    } else {
        [0.0; 3]
    };
    (RgbToSpectrumTable::srgb().coefficients(c), scale)
}

impl Spectrum {
    /// A bounded RGB reflectance (each component in [0, 1]).
    pub fn rgb_albedo(rgb: [f32; 3]) -> Result<Self, SpectrumError> {
        check_rgb(rgb)?;
        if rgb.iter().any(|&c| c > 1.0) {
            return Err(SpectrumError::ReflectanceOutOfRange(rgb[0], rgb[1], rgb[2]));
        }
        Ok(Spectrum::RgbAlbedo {
            coeffs: RgbToSpectrumTable::srgb().coefficients(rgb),
        })
    }
    /// An unbounded, non-negative RGB quantity.
    pub fn rgb_unbounded(rgb: [f32; 3]) -> Result<Self, SpectrumError> {
        check_rgb(rgb)?;
        let (coeffs, scale) = unbounded_coeffs(rgb);
        Ok(Spectrum::RgbUnbounded { coeffs, scale })
    }
    /// An RGB emission (times D65).
    pub fn rgb_illuminant(rgb: [f32; 3]) -> Result<Self, SpectrumError> {
        check_rgb(rgb)?;
        let (coeffs, scale) = unbounded_coeffs(rgb);
        Ok(Spectrum::RgbIlluminant { coeffs, scale })
    }

    /// Value at one wavelength (nm).
    #[inline]
    pub fn eval(&self, lambda: f32) -> f32 {
        match self {
            Spectrum::Constant(v) => *v,
            Spectrum::Table(t) => t.eval(lambda),
            Spectrum::Blackbody { temperature, scale } => {
                if (LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
                    scale * blackbody(lambda, *temperature)
                } else {
                    0.0
                }
            }
            Spectrum::D65 { scale } => scale * d65(lambda),
            Spectrum::RgbAlbedo { coeffs } => sigmoid_polynomial(*coeffs, lambda),
            Spectrum::RgbUnbounded { coeffs, scale } => scale * sigmoid_polynomial(*coeffs, lambda),
            Spectrum::RgbIlluminant { coeffs, scale } => {
                scale * sigmoid_polynomial(*coeffs, lambda) * d65(lambda)
            }
        }
    }

    /// Values at the wavelengths of a path.
    #[inline]
    pub fn sample(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        // One match, then the four wavelengths together; each arm performs `eval`'s operations
        // in `eval`'s order, so the values are the same.
        let l = Vec4::from_array(wl.lambda);
        let v = match self {
            Spectrum::Constant(v) => Vec4::splat(*v),
            Spectrum::RgbAlbedo { coeffs } => sigmoid_polynomial4(*coeffs, l),
            Spectrum::RgbUnbounded { coeffs, scale } => {
                Vec4::splat(*scale) * sigmoid_polynomial4(*coeffs, l)
            }
            Spectrum::RgbIlluminant { coeffs, scale } => {
                Vec4::splat(*scale) * sigmoid_polynomial4(*coeffs, l) * d65_4(l)
            }
            Spectrum::D65 { scale } => Vec4::splat(*scale) * d65_4(l),
            Spectrum::Table(_) | Spectrum::Blackbody { .. } => return self.sample_tabulated(wl),
        };
        SampledSpectrum(v.to_array())
    }

    /// [`Self::sample`] of tables and black bodies: kept out of line so that the common
    /// arms above stay small where they are inlined.
    #[inline(never)]
    fn sample_tabulated(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Spectrum::Table(t) => SampledSpectrum(t.eval4(wl.lambda)),
            _ => SampledSpectrum(wl.lambda.map(|l| self.eval(l))),
        }
    }

    /// True when the spectrum is 0 everywhere it can be evaluated.
    pub fn is_zero(&self) -> bool {
        match self {
            Spectrum::Constant(v) => *v == 0.0,
            Spectrum::Table(t) => t.values().iter().all(|&v| v == 0.0),
            Spectrum::Blackbody { scale, .. } | Spectrum::D65 { scale } => *scale == 0.0,
            Spectrum::RgbUnbounded { scale, .. } | Spectrum::RgbIlluminant { scale, .. } => {
                *scale == 0.0
            }
            Spectrum::RgbAlbedo { .. } => false,
        }
    }

    /// An upper bound of the value over 360–830 nm (exact for constants and tables).
    pub fn max_value(&self) -> f32 {
        match self {
            Spectrum::Constant(v) => *v,
            Spectrum::Table(t) => t.max_value(),
            _ => (0..=470)
                .map(|i| self.eval(LAMBDA_MIN + i as f32))
                .fold(0.0, f32::max),
        }
    }

    /// Luminance-weighted mean over the visible range, ∫ s ȳ dλ / ∫ ȳ dλ: the scalar "power"
    /// used to choose between lights.
    pub fn luminance_mean(&self) -> f32 {
        super::cie::spectrum_to_xyz(|l| self.eval(l))[1]
    }

    /// Mean value over 360–830 nm (1 nm steps).
    pub fn mean(&self) -> f32 {
        let n = (LAMBDA_MAX - LAMBDA_MIN) as usize + 1;
        (0..n)
            .map(|i| self.eval(LAMBDA_MIN + i as f32) as f64)
            .sum::<f64>() as f32
            / n as f32
    }

    /// Multiplies the spectrum by a constant.
    pub fn scaled(self, k: f32) -> Spectrum {
        match self {
            Spectrum::Constant(v) => Spectrum::Constant(v * k),
            Spectrum::Table(t) => {
                let values = t.values.iter().map(|v| v * k).collect();
                Spectrum::Table(PiecewiseLinear::from_checked(t.lambda, values))
            }
            Spectrum::Blackbody { temperature, scale } => Spectrum::Blackbody {
                temperature,
                scale: scale * k,
            },
            Spectrum::D65 { scale } => Spectrum::D65 { scale: scale * k },
            Spectrum::RgbAlbedo { coeffs } => Spectrum::RgbUnbounded { coeffs, scale: k },
            Spectrum::RgbUnbounded { coeffs, scale } => Spectrum::RgbUnbounded {
                coeffs,
                scale: scale * k,
            },
            Spectrum::RgbIlluminant { coeffs, scale } => Spectrum::RgbIlluminant {
                coeffs,
                scale: scale * k,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::cie::spectrum_to_xyz;
    use super::super::color::xyz_to_linear_srgb;
    use super::*;

    /// Wavelengths (nm) to compare `sample` with `eval` at: random ones over and beyond the
    /// visible range, the range's bounds and their float neighbours, and `extra` (table nodes).
    fn test_wavelengths(extra: &[f32]) -> Vec<f32> {
        let mut rng = crate::sampler::Pcg32::new(7, 3);
        let mut l: Vec<f32> = (0..4000).map(|_| 300.0 + 600.0 * rng.uniform()).collect();
        for e in [LAMBDA_MIN, LAMBDA_MAX, 500.0].iter().chain(extra) {
            l.extend([e.next_down(), *e, e.next_up()]);
        }
        // Far outside too (not ±∞: 0·∞ makes a NaN whose propagation through min/max is the
        // platform's; no wavelength is ever infinite).
        l.extend([0.0, -1.0, 1e30, -1e30]);
        while !l.len().is_multiple_of(4) {
            l.push(550.0);
        }
        l
    }

    /// `sample` (four lanes at once) gives `eval`'s values bit for bit, for every variant.
    #[test]
    fn sample_matches_eval_bit_for_bit() {
        let irregular: Vec<f32> = (0..40)
            .map(|i| 350.0 + 12.5 * i as f32 + (i % 3) as f32)
            .collect();
        let irregular_values: Vec<f32> = (0..40).map(|i| ((i * 7) % 11) as f32 * 0.1).collect();
        let mut spectra = vec![
            Spectrum::Constant(0.3),
            Spectrum::Table(PiecewiseLinear::new(vec![550.0], vec![2.0]).unwrap()),
            Spectrum::Table(PiecewiseLinear::new(vec![400.0, 700.0], vec![0.5, 1.5]).unwrap()),
            Spectrum::Table(
                PiecewiseLinear::new(
                    vec![360.0, 450.0, 520.0, 600.0, 700.0, 830.0],
                    vec![0.3, 0.35, 0.6, 0.8, 0.75, 0.7],
                )
                .unwrap(),
            ),
            Spectrum::Table(PiecewiseLinear::new(irregular, irregular_values).unwrap()),
            // Nodes less than 1 nm apart, from a fractional start (several per grid entry).
            Spectrum::Table(
                PiecewiseLinear::new(
                    (0..300).map(|i| 480.37 + 0.31 * i as f32).collect(),
                    (0..300).map(|i| ((i * 13) % 7) as f32).collect(),
                )
                .unwrap(),
            ),
            // One more node than the counting search takes.
            Spectrum::Table(
                PiecewiseLinear::new(
                    (0..=COUNTING_SEARCH_MAX)
                        .map(|i| 380.0 + 50.0 * i as f32)
                        .collect(),
                    (0..=COUNTING_SEARCH_MAX).map(|i| i as f32).collect(),
                )
                .unwrap(),
            ),
            // Too wide for a grid: bisection.
            Spectrum::Table(
                PiecewiseLinear::new(
                    vec![300.0, 410.0, 415.5, 600.0, 720.0, 800.0, 820.0, 840.0, 1e5],
                    vec![1.0, 2.0, 0.5, 4.0, 3.0, 2.0, 1.0, 0.5, 0.25],
                )
                .unwrap(),
            ),
            Spectrum::Blackbody {
                temperature: 3200.0,
                scale: 1e-4,
            },
            Spectrum::D65 { scale: 2.5 },
        ];
        for rgb in [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.5, 0.5, 0.5],
            [0.725, 0.71, 0.68],
            [0.63, 0.065, 0.05],
            [0.14, 0.45, 0.091],
            [0.0, 0.0, 1.0],
        ] {
            spectra.push(Spectrum::rgb_albedo(rgb).unwrap());
            spectra.push(Spectrum::rgb_unbounded(rgb.map(|v| 3.0 * v)).unwrap());
            spectra.push(Spectrum::rgb_illuminant(rgb.map(|v| 17.0 * v)).unwrap());
        }
        for s in &spectra {
            let nodes = match s {
                Spectrum::Table(t) => t.wavelengths().to_vec(),
                _ => vec![],
            };
            let l = test_wavelengths(&nodes);
            for c in l.chunks_exact(4) {
                let wl = SampledWavelengths {
                    lambda: [c[0], c[1], c[2], c[3]],
                    pdf: [1.0; 4],
                };
                let got = s.sample(&wl);
                for k in 0..4 {
                    let want = s.eval(c[k]);
                    assert_eq!(
                        got[k].to_bits(),
                        want.to_bits(),
                        "{s:?} at {} nm: sample {} eval {want}",
                        c[k],
                        got[k]
                    );
                }
            }
        }
    }

    #[test]
    fn table_is_zero_outside_and_linear_inside() {
        let t = PiecewiseLinear::new(vec![400.0, 500.0, 600.0], vec![1.0, 3.0, 2.0]).unwrap();
        assert_eq!(t.eval(399.9), 0.0);
        assert_eq!(t.eval(600.1), 0.0);
        assert_eq!(t.eval(400.0), 1.0);
        assert_eq!(t.eval(600.0), 2.0);
        assert!((t.eval(450.0) - 2.0).abs() < 1e-6);
        assert!((t.eval(575.0) - 2.25).abs() < 1e-6);
    }

    #[test]
    fn table_rejects_bad_input() {
        assert_eq!(
            PiecewiseLinear::new(vec![], vec![]),
            Err(SpectrumError::EmptyTable)
        );
        assert!(matches!(
            PiecewiseLinear::new(vec![500.0, 400.0], vec![1.0, 1.0]),
            Err(SpectrumError::NotIncreasing(..))
        ));
        assert!(matches!(
            PiecewiseLinear::new(vec![400.0, 500.0], vec![1.0, f32::NAN]),
            Err(SpectrumError::NotFinite(_))
        ));
        assert!(Spectrum::rgb_albedo([1.5, 0.0, 0.0]).is_err());
        assert!(Spectrum::rgb_illuminant([-1.0, 0.0, 0.0]).is_err());
    }

    #[test]
    fn planck_values() {
        // Planck's law at 500 nm and 5000 K: 1.2107e13 W·m⁻³·sr⁻¹ (hand computation).
        let b = blackbody(500.0, 5000.0);
        assert!((b / 1.2107e4 - 1.0).abs() < 1e-3, "{b}");
        // Wien's displacement law: peak at b/T with b = 2.897771955e-3 m·K.
        let t = 6000.0;
        let peak = (300..1000)
            .map(|l| (l as f32, blackbody(l as f32, t)))
            .fold((0.0, 0.0), |a, x| if x.1 > a.1 { x } else { a })
            .0;
        assert!((peak - 2.897_772e6 / t).abs() <= 1.0, "peak {peak}");
    }

    /// A blackbody's chromaticity lies on Planck's locus: compare with the CIE 1960 (u, v) of
    /// Krystek's (1985) rational approximation of the locus (accurate to ~1e-4 over 1000–15000 K).
    #[test]
    fn blackbody_chromaticity_on_planck_locus() {
        for t in [2000.0f32, 3000.0, 4000.0, 5500.0, 6500.0, 10000.0] {
            let s = Spectrum::Blackbody {
                temperature: t,
                scale: 1.0,
            };
            let xyz = spectrum_to_xyz(|l| s.eval(l));
            let d = xyz[0] + 15.0 * xyz[1] + 3.0 * xyz[2];
            let (u, v) = (4.0 * xyz[0] / d, 6.0 * xyz[1] / d);
            let t = t as f64;
            // Krystek 1985, "An algorithm to calculate correlated colour temperature", eq. 1.
            let uk = (0.860117757 + 1.54118254e-4 * t + 1.28641212e-7 * t * t)
                / (1.0 + 8.42420235e-4 * t + 7.08145163e-7 * t * t);
            let vk = (0.317398726 + 4.22806245e-5 * t + 4.20481691e-8 * t * t)
                / (1.0 - 2.89741816e-5 * t + 1.61456053e-7 * t * t);
            assert!(
                (u as f64 - uk).abs() < 2e-4 && (v as f64 - vk).abs() < 2e-4,
                "T = {t}: (u, v) = ({u}, {v}), locus ({uk}, {vk})"
            );
        }
    }

    #[test]
    fn rgb_illuminant_lands_as_its_rgb() {
        for rgb in [
            [1.0, 1.0, 1.0],
            [0.8, 0.2, 0.1],
            [2.0, 5.0, 0.5],
            [0.0, 0.0, 3.0],
        ] {
            let s = Spectrum::rgb_illuminant(rgb).unwrap();
            let out = xyz_to_linear_srgb(spectrum_to_xyz(|l| s.eval(l)));
            for k in 0..3 {
                let tol = 2e-3 * rgb[0].max(rgb[1]).max(rgb[2]);
                assert!((out[k] - rgb[k]).abs() < tol, "{rgb:?} → {out:?}");
            }
        }
    }

    /// Round trip of bounded RGB reflectances: upsampled, lit by D65, integrated against the
    /// CMFs, back in sRGB within 1e-3 (issue 2's acceptance check).
    #[test]
    fn rgb_reflectance_round_trip() {
        let mut worst = 0.0f32;
        let steps = 8;
        for i in 0..=steps {
            for j in 0..=steps {
                for k in 0..=steps {
                    let rgb = [i, j, k].map(|v| v as f32 / steps as f32);
                    let s = Spectrum::rgb_albedo(rgb).unwrap();
                    let out = xyz_to_linear_srgb(spectrum_to_xyz(|l| s.eval(l) * d65(l)));
                    for c in 0..3 {
                        worst = worst.max((out[c] - rgb[c]).abs());
                    }
                }
            }
        }
        assert!(worst < 1e-3, "worst round-trip error {worst}");
    }
}
