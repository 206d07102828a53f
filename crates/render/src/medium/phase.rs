//! Phase functions: the angular distribution of light scattered in a medium.
//!
//! Directions follow pbrt-v4: `wo` points from the scattering point back along the path (for a
//! camera path, −ray.d) and `wi` is the new direction. The scattering angle θ is the angle
//! between the propagation directions before and after the event, so cos θ = −wo·wi, and
//! forward scattering (g > 0) sends `wi` close to −`wo`.
//!
//! Every phase function is normalised over the sphere (∫ p dω = 1), so [`PhaseFunction::eval`]
//! is both the value and, for the hero wavelength, the density of [`PhaseFunction::sample`].
//! Where the value depends on wavelength, `eval` returns it per wavelength and `pdf` is the
//! hero's, so that the secondary wavelengths are weighted by value / hero pdf.
//!
//! Forward peaks of Lorenz–Mie phase functions are narrower than f32 resolves in cos θ near 1
//! (a lobe of width 10⁻⁴ rad has 1 − cos θ ≈ 5·10⁻⁹). So the functions here work with
//! x = 1 − cos θ = |wo + wi|²/2 and y = 1 + cos θ = |wo − wi|²/2, each computed from the
//! directions with full relative precision near its zero, and the tables are stored over x.
//!
//! | variant | Mitsuba 3 plugin | p(θ) |
//! |---|---|---|
//! | [`PhaseFunction::Isotropic`] | `isotropic` | 1/4π |
//! | [`PhaseFunction::HenyeyGreenstein`] | `hg` | (1 − g²)/4π (1 + g² − 2g cos θ)^{3/2} |
//! | [`PhaseFunction::Rayleigh`] | `rayleigh` | 3/16π (1 + cos²θ) |
//! | [`PhaseFunction::Tabulated`] | `tabphase` | linear in cos θ on a uniform grid |
//! | [`PhaseFunction::SpectralTabulated`] | (ours: `tabphase_spectral`) | a table per wavelength |

use crate::geometry::Frame;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;
use std::sync::Arc;

/// A sampled scattering direction.
#[derive(Clone, Copy, Debug)]
pub struct PhaseSample {
    /// The new direction (world space, unit length).
    pub wi: Vec3,
    /// p(wo, wi) at each wavelength of the path (sr⁻¹).
    pub value: SampledSpectrum,
    /// Density of `wi` (per steradian) for the hero wavelength.
    pub pdf: f32,
}

/// The phase functions of turbid.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseFunction {
    /// p = 1/4π (Mitsuba's `isotropic`).
    Isotropic,
    /// Henyey & Greenstein (1941) with asymmetry `g` ∈ (−1, 1) (Mitsuba's `hg`).
    HenyeyGreenstein {
        /// Mean cosine of the scattering angle.
        g: f32,
    },
    /// Scattering by particles much smaller than the wavelength, unpolarised:
    /// p = 3/16π (1 + cos²θ) (Mitsuba's `rayleigh`).
    Rayleigh,
    /// A table over cos θ on a uniform grid, the same at every wavelength (Mitsuba's `tabphase`).
    Tabulated(Arc<TabulatedPhase>),
    /// A table over a shared non-uniform cos θ grid for each of a set of wavelengths (the form of
    /// Lorenz–Mie results; ours, `tabphase_spectral` in scene files).
    SpectralTabulated(Arc<SpectralTabulatedPhase>),
}

/// Why a phase-function table was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhaseError {
    /// Fewer entries than the table needs.
    #[error("{what} needs at least {min} entries, got {got}")]
    TooFew {
        /// Which input.
        what: &'static str,
        /// The minimum.
        min: usize,
        /// What was given.
        got: usize,
    },
    /// Sizes that do not fit together.
    #[error("{what}: expected {expected} entries, got {got}")]
    SizeMismatch {
        /// Which input.
        what: &'static str,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// A NaN or infinite entry.
    #[error("{what}[{index}] = {value} is not finite")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A negative phase-function value.
    #[error("{what}[{index}] = {value} is negative")]
    Negative {
        /// Which input.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Entries that must ascend strictly do not.
    #[error(
        "{what} must ascend strictly (entry {index} = {value} does not exceed the one before)"
    )]
    NotAscending {
        /// Which input.
        what: &'static str,
        /// Index of the offending entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A wavelength that is not positive.
    #[error("wavelength {0} nm must be positive")]
    BadWavelength(f64),
    /// The cos θ grid does not span [−1, 1].
    #[error("the cos θ grid must run from −1 to 1, found {first} … {last}")]
    BadRange {
        /// The first node.
        first: f64,
        /// The last node.
        last: f64,
    },
    /// A table (at one wavelength) that integrates to zero.
    #[error("the phase function at {wavelength} nm integrates to zero")]
    ZeroIntegral {
        /// The wavelength (nm; 0 for a table without wavelengths).
        wavelength: f32,
    },
    /// [`SpectralTabulatedPhase::from_fn`] did not reach its tolerance.
    #[error(
        "the phase function needs more than {max_knots} knots for relative tolerance {rel_tol}"
    )]
    Tolerance {
        /// The tolerance asked for.
        rel_tol: f64,
        /// The knot limit.
        max_knots: usize,
    },
    /// A tolerance outside (0, 1).
    #[error("relative tolerance {0} must lie in (0, 1)")]
    BadTolerance(f64),
}

/// 1/4π.
const INV_4PI: f32 = 0.25 / PI;
/// 1/2π.
const INV_2PI: f32 = 0.5 / PI;
/// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// (1 − cos θ, 1 + cos θ) of the scattering angle between `wo` and `wi` (cos θ = −wo·wi), as
/// |wo + wi|²/2 and |wo − wi|²/2: for unit vectors these are exact identities, and each keeps
/// full relative precision where it is small (at the forward and the backward peak).
#[inline]
fn scattering_cosines(wo: Vec3, wi: Vec3) -> (f32, f32) {
    (
        (0.5 * (wo + wi).length_squared()).min(2.0),
        (0.5 * (wo - wi).length_squared()).min(2.0),
    )
}

/// The unit direction at scattering angle θ from the unit propagation direction `d`, given
/// x = 1 − cos θ and y = 1 + cos θ (sin θ = √(xy)), at azimuth 2π·`u_phi`.
#[inline]
fn scatter_direction(d: Vec3, x: f32, y: f32, u_phi: f32) -> Vec3 {
    let sin_theta = (x * y).max(0.0).sqrt();
    let cos_theta = 0.5 * (y - x);
    let (sin_phi, cos_phi) = crate::fastexp::sin_cos_turn(u_phi);
    let local = Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta);
    Frame::from_normal(d).to_world(local).normalize()
}

/// The direction at scattering angle `cos_theta` and azimuth 2π·`u_phi` from the propagation
/// direction `d`.
#[inline]
pub fn direction_from_cos(d: Vec3, cos_theta: f32, u_phi: f32) -> Vec3 {
    let c = cos_theta.clamp(-1.0, 1.0);
    scatter_direction(d, 1.0 - c, 1.0 + c, u_phi)
}

/// Henyey–Greenstein density in terms of cos θ (sr⁻¹) (Henyey & Greenstein 1941, eq. 4).
#[inline]
pub fn henyey_greenstein(cos_theta: f32, g: f32) -> f32 {
    let c = cos_theta.clamp(-1.0, 1.0);
    hg_xy(1.0 - c, 1.0 + c, g)
}

/// Henyey–Greenstein density (sr⁻¹) from x = 1 − cos θ and y = 1 + cos θ
/// (Henyey & Greenstein 1941, eq. 4): the denominator 1 + g² − 2g cos θ is written
/// (1 − g)² + 2g·x for g ≥ 0 and (1 + g)² − 2g·y for g < 0, free of cancellation at the peak.
#[inline]
fn hg_xy(x: f32, y: f32, g: f32) -> f32 {
    let denom = if g >= 0.0 {
        (1.0 - g) * (1.0 - g) + 2.0 * g * x
    } else {
        (1.0 + g) * (1.0 + g) - 2.0 * g * y
    }
    .max(f32::MIN_POSITIVE);
    INV_4PI * (1.0 - g * g) / (denom * denom.sqrt())
}

/// 1 − cos θ of a Henyey–Greenstein sample for g ≥ 0 from a uniform `u` (u = 0 is forward).
///
/// The inverse CDF cos θ = (1 + g² − s²)/2g, s = (1 − g²)/(1 + g − 2gu) (pbrt-v4 eq. 11.12)
/// rearranges to 1 − cos θ = 2(1 − g)² u (1 + g − gu)/(1 + g − 2gu)², which neither cancels at
/// the forward peak nor divides by g (g = 0 gives 2u, the isotropic case).
#[inline]
fn hg_sample_x(u: f32, g: f32) -> f32 {
    let d = 1.0 + g - 2.0 * g * u;
    (2.0 * (1.0 - g) * (1.0 - g) * u * (1.0 + g - g * u) / (d * d)).clamp(0.0, 2.0)
}

/// (1 − cos θ, 1 + cos θ) of a Henyey–Greenstein sample: for g < 0 the sample of −g mirrored,
/// since p_g(cos θ) = p_−g(−cos θ).
#[inline]
fn hg_sample_xy(u: f32, g: f32) -> (f32, f32) {
    if g >= 0.0 {
        let x = hg_sample_x(u, g);
        (x, 2.0 - x)
    } else {
        let y = hg_sample_x(u, -g);
        (2.0 - y, y)
    }
}

/// Inverts the Henyey–Greenstein CDF: cos θ for a uniform `u` (pbrt-v4, eq. 11.12, in the
/// cancellation-free form of `hg_sample_x`).
#[inline]
pub fn sample_henyey_greenstein_cos(u: f32, g: f32) -> f32 {
    let (x, y) = hg_sample_xy(u, g);
    if x < y {
        1.0 - x
    } else {
        y - 1.0
    }
}

/// The Rayleigh phase function 3/16π (1 + cos²θ) (sr⁻¹), unpolarised (Rayleigh 1871; as
/// Mitsuba 3's `rayleigh`, Frisvad et al. 2007 §2).
#[inline]
pub fn rayleigh(cos_theta: f32) -> f32 {
    3.0 / (16.0 * PI) * (1.0 + cos_theta * cos_theta)
}

/// Inverts the Rayleigh CDF exactly: cos θ for a uniform `u`.
///
/// F(μ) = ½ + ⅜ (μ + μ³/3) = u is the depressed cubic μ³ + 3μ − 2z = 0, z = 2(2u − 1), whose one
/// real root is (Cardano) ∛(z + √(z² + 1)) + ∛(z − √(z² + 1)) = A − 1/A with
/// A = ∛(|z| + √(z² + 1)), the sign of z restored (the root is odd in z) so nothing cancels.
#[inline]
pub fn sample_rayleigh_cos(u: f32) -> f32 {
    let z = 2.0 * (2.0 * u - 1.0);
    let a = (z.abs() + (z * z + 1.0).sqrt()).cbrt();
    (a - 1.0 / a).copysign(z).clamp(-1.0, 1.0)
}

/// Knots x₀ = 0 < x₁ < … < x_{n−1} = 2 of x = 1 − cos θ (x = 0 is forward scattering), shared by
/// the rows of a table.
#[derive(Clone, Debug, PartialEq)]
struct Knots {
    x: Vec<f32>,
    /// (n − 1)/2 when the knots are uniform (direct lookup), 0 otherwise (binary search).
    inv_step: f32,
}

impl Knots {
    /// The cell i with xᵢ ≤ x ≤ xᵢ₊₁ and the position t ∈ [0, 1] of x within it.
    #[inline]
    fn locate(&self, x: f32) -> (usize, f32) {
        let k = &self.x;
        let n = k.len();
        let i = if self.inv_step > 0.0 {
            ((x * self.inv_step) as usize).min(n - 2)
        } else {
            k.partition_point(|&v| v <= x).clamp(1, n - 1) - 1
        };
        let t = ((x - k[i]) / (k[i + 1] - k[i])).clamp(0.0, 1.0);
        (i, t)
    }
}

/// One normalised piecewise-linear density over x = 1 − cos θ on [`Knots`].
#[derive(Clone, Debug, PartialEq)]
struct Row {
    /// Density in x at the knots: ∫₀² q dx = 1 and p = q/2π per steradian (dω = dx dφ).
    q: Vec<f32>,
    /// ∫₀^{xᵢ} q dx at the knots, from 0 (forward) to 1.
    cdf: Vec<f32>,
    /// ∫ cos θ q dx, exact for the interpolant.
    mean_cosine: f32,
}

impl Row {
    /// Normalises values `v` (any positive multiple of p) at knots `x`; `None` if the
    /// interpolant integrates to zero. Integrals are the trapezoid rule, exact for it.
    fn new(x: &[f32], v: &[f64]) -> Option<Row> {
        let n = x.len();
        let mut cdf = vec![0f64; n];
        let mut mean = 0.0;
        for i in 1..n {
            let (x0, x1) = (f64::from(x[i - 1]), f64::from(x[i]));
            let h = x1 - x0;
            cdf[i] = cdf[i - 1] + 0.5 * h * (v[i - 1] + v[i]);
            // ∫ (1 − x) q dx over the cell (Simpson, exact for the quadratic integrand).
            let (m0, m1) = (1.0 - x0, 1.0 - x1);
            mean += h / 6.0 * (v[i - 1] * (2.0 * m0 + m1) + v[i] * (m0 + 2.0 * m1));
        }
        let total = cdf[n - 1];
        if !(total > 0.0 && total.is_finite()) {
            return None;
        }
        let mut cdf: Vec<f32> = cdf.iter().map(|&c| (c / total) as f32).collect();
        cdf[n - 1] = 1.0;
        Some(Row {
            q: v.iter().map(|&v| (v / total) as f32).collect(),
            cdf,
            mean_cosine: (mean / total) as f32,
        })
    }

    /// q in cell `i` at position `t`.
    #[inline]
    fn at(&self, i: usize, t: f32) -> f32 {
        self.q[i] + t * (self.q[i + 1] - self.q[i])
    }

    /// x distributed by q, from a uniform `u` ∈ [0, 1): the cell by the CDF, then within it the
    /// root t ∈ [0, 1] of h (q₀t + (q₁ − q₀)t²/2) = u − cdfᵢ in the stable form
    /// t = 2M / (q₀ + √(q₀² + 2(q₁ − q₀)M)), M = (u − cdfᵢ)/h (the discriminant lies between q₀²
    /// and q₁² and the denominator does not cancel).
    #[inline]
    fn sample(&self, knots: &Knots, u: f32) -> f32 {
        let n = self.cdf.len();
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, n - 1) - 1;
        let (x0, x1) = (f64::from(knots.x[i]), f64::from(knots.x[i + 1]));
        let h = x1 - x0;
        let m = (f64::from(u) - f64::from(self.cdf[i])).max(0.0) / h;
        let (q0, q1) = (f64::from(self.q[i]), f64::from(self.q[i + 1]));
        let den = q0 + (q0 * q0 + 2.0 * (q1 - q0) * m).max(0.0).sqrt();
        let t = if den > 0.0 {
            (2.0 * m / den).min(1.0)
        } else {
            0.0
        };
        (x0 + t * h) as f32
    }
}

/// Checks that every value is finite and non-negative.
fn check_values(what: &'static str, v: &[f64]) -> Result<(), PhaseError> {
    for (index, &value) in v.iter().enumerate() {
        if !value.is_finite() {
            return Err(PhaseError::NotFinite { what, index, value });
        }
        if value < 0.0 {
            return Err(PhaseError::Negative { what, index, value });
        }
    }
    Ok(())
}

/// Mitsuba 3's `tabphase`: phase-function values on a uniform grid of cos θ from −1 to 1,
/// linear in between, normalised by the plugin.
///
/// **Orientation** (checked against the Mitsuba 3 source, `src/phase/tabphase.cpp` and
/// `src/phase/tests/test_tabphase.py` of mitsuba-renderer/mitsuba3): the table is laid out in
/// the *physics* convention, cos θ being the cosine between the propagation directions before
/// and after scattering. So `values[0]` is cos θ = −1, *backward* scattering, and the last value
/// is cos θ = 1, *forward* scattering. In Mitsuba's own terms `eval_pdf` looks the table up at
/// cos θ = −dot(wo, mi.wi), where `mi.wi` = −ray.d points back along the path (our `wo`; set,
/// with the sampling frame `Frame3f(mi.wi)`, in `src/render/medium.cpp`) and Mitsuba's `wo` is
/// the new direction (our `wi`): the same cos θ = −wo·wi as ours, so the values are used as
/// given. The source says it in its comment: "The data is laid out in
/// physics convention (with cos θ = 1 corresponding to forward scattering)", and its test
/// `test_sample` asserts that the values `0, 0.5, 1` give a forward sample and pdf 1/2π.
///
/// History: the look-up (`eval`) has always used this orientation; `sample` was made to agree
/// with it in two steps. The enoki-era code (the plugin first named `lut`, added as `tabphase`
/// by mitsuba3 PR #28, 2021) built the sampled direction as `mi.to_world(local)` in the frame
/// around `mi.wi`, so it drew from the mirrored table (cos θ → −cos θ) while the integrator took
/// the sample's weight as 1: bounces followed the mirrored function, emitter samples the right
/// one. A later version negated the direction (`wo = -mi.to_world(wo)`, now correct) but still
/// returned the pdf of −cos θ, which entered only the MIS weights; the current one returns the
/// pdf at the sampled physics-convention cos θ′ and carries the orientation test. turbid follows
/// the current plugin: value, pdf and samples all use the table at cos θ = −wo·wi.
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedPhase {
    knots: Knots,
    row: Row,
}

impl TabulatedPhase {
    /// A table from `values` (≥ 2, finite, non-negative, not all zero) at cos θ = −1 + 2i/(n − 1)
    /// (so `values[0]` is backward scattering, see the type's documentation); the scale of the
    /// values does not matter.
    pub fn new(values: Vec<f32>) -> Result<Self, PhaseError> {
        let n = values.len();
        if n < 2 {
            return Err(PhaseError::TooFew {
                what: "tabphase values",
                min: 2,
                got: n,
            });
        }
        let v: Vec<f64> = values.iter().rev().map(|&v| f64::from(v)).collect();
        check_values("tabphase values", &v).map_err(|e| match e {
            // Report indices in the caller's order.
            PhaseError::NotFinite { what, index, value } => PhaseError::NotFinite {
                what,
                index: n - 1 - index,
                value,
            },
            PhaseError::Negative { what, index, value } => PhaseError::Negative {
                what,
                index: n - 1 - index,
                value,
            },
            e => e,
        })?;
        // Knot j is x = 1 − cos θ = 2j/(n − 1), i.e. value n − 1 − j.
        let x: Vec<f32> = (0..n)
            .map(|j| (2.0 * j as f64 / (n - 1) as f64) as f32)
            .collect();
        let row = Row::new(&x, &v).ok_or(PhaseError::ZeroIntegral { wavelength: 0.0 })?;
        Ok(TabulatedPhase {
            knots: Knots {
                x,
                inv_step: (n - 1) as f32 / 2.0,
            },
            row,
        })
    }

    /// p (sr⁻¹) at x = 1 − cos θ.
    #[inline]
    fn value_x(&self, x: f32) -> f32 {
        let (i, t) = self.knots.locate(x);
        self.row.at(i, t) * INV_2PI
    }

    /// p(cos θ) (sr⁻¹), normalised.
    pub fn eval(&self, cos_theta: f32) -> f32 {
        self.value_x(1.0 - cos_theta.clamp(-1.0, 1.0))
    }

    /// Mean cosine of the scattering angle (exact for the interpolated table).
    pub fn mean_cosine(&self) -> f32 {
        self.row.mean_cosine
    }
}

/// A phase function tabulated per wavelength on one shared, non-uniform grid of cos θ — the form
/// of Lorenz–Mie results, whose forward peaks reach g > 0.99.
///
/// Each wavelength's table is linear in cos θ between the nodes and normalised at construction
/// (2π ∫ p dμ = 1, trapezoid rule, exact for it). Between two table wavelengths λa < λ < λb the
/// function is (1 − t) p_a + t p_b with t = (λ − λa)/(λb − λa); outside the table it is the
/// nearest end's. [`PhaseFunction::eval`] gives the value at each wavelength of a path;
/// `pdf` and `sample` are the hero wavelength's, sampled exactly: row a with probability 1 − t or
/// row b with probability t, then the inverse of that row's piecewise-linear CDF.
///
/// The grid is stored as x = 1 − cos θ in f32, so a node may sit at 1 − cos θ = 10⁻¹⁰; give
/// the nodes in f64 ([`Self::new_f64`]) or let [`Self::from_fn`] place them where a peak needs
/// that resolution.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralTabulatedPhase {
    wavelengths: Vec<f32>,
    knots: Knots,
    rows: Vec<Row>,
}

/// Most knots [`SpectralTabulatedPhase::from_fn`] places.
const MAX_KNOTS: usize = 1 << 16;

impl SpectralTabulatedPhase {
    /// A table from `wavelengths` (nm, ascending), nodes `cos_theta` (ascending from −1 to 1)
    /// and `values` row-major \[wavelength\]\[cos θ\] (finite, non-negative, each row with a
    /// positive integral; the scale of a row does not matter).
    pub fn new(
        wavelengths: Vec<f32>,
        cos_theta: Vec<f32>,
        values: Vec<f32>,
    ) -> Result<Self, PhaseError> {
        let mu: Vec<f64> = cos_theta.iter().map(|&c| f64::from(c)).collect();
        let v: Vec<f64> = values.iter().map(|&c| f64::from(c)).collect();
        Self::new_f64(wavelengths, &mu, &v)
    }

    /// [`Self::new`] with the nodes and values in f64 (so that nodes within 10⁻⁷ of cos θ = 1,
    /// where f32 cos θ has no resolution, keep their place).
    pub fn new_f64(
        wavelengths: Vec<f32>,
        cos_theta: &[f64],
        values: &[f64],
    ) -> Result<Self, PhaseError> {
        check_wavelengths(&wavelengths)?;
        let n = cos_theta.len();
        if n < 2 {
            return Err(PhaseError::TooFew {
                what: "cos_theta",
                min: 2,
                got: n,
            });
        }
        for (index, &c) in cos_theta.iter().enumerate() {
            if !c.is_finite() {
                return Err(PhaseError::NotFinite {
                    what: "cos_theta",
                    index,
                    value: c,
                });
            }
            if index > 0 && !(c > cos_theta[index - 1]) {
                return Err(PhaseError::NotAscending {
                    what: "cos_theta",
                    index,
                    value: c,
                });
            }
        }
        let (first, last) = (cos_theta[0], cos_theta[n - 1]);
        if (first + 1.0).abs() > 1e-6 || (last - 1.0).abs() > 1e-6 {
            return Err(PhaseError::BadRange { first, last });
        }
        let expected = wavelengths.len() * n;
        if values.len() != expected {
            return Err(PhaseError::SizeMismatch {
                what: "values ([wavelength][cos θ])",
                expected,
                got: values.len(),
            });
        }
        check_values("values", values)?;
        // Knot j is node n − 1 − j; the ends are exactly 0 and 2.
        let mut x: Vec<f32> = (0..n)
            .map(|j| (1.0 - cos_theta[n - 1 - j]) as f32)
            .collect();
        x[0] = 0.0;
        x[n - 1] = 2.0;
        for j in 1..n {
            if !(x[j] > x[j - 1]) {
                return Err(PhaseError::NotAscending {
                    what: "cos_theta (1 − cos θ in f32)",
                    index: n - 1 - j,
                    value: cos_theta[n - 1 - j],
                });
            }
        }
        let rows = values
            .chunks(n)
            .map(|r| r.iter().rev().copied().collect::<Vec<f64>>())
            .collect::<Vec<_>>();
        Self::from_knots(wavelengths, x, &rows)
    }

    /// Tabulates `f(λ, cos θ)` (λ in nm; any positive multiple of p) at `wavelengths` on a
    /// grid it adapts itself, so that linear interpolation in cos θ is within `rel_tol` of `f`
    /// at every wavelength (relative to f, with a floor of 10⁻³ of f's mean for its zeros).
    ///
    /// The grid starts from θ uniform over 128 intervals plus 1 − cos θ log-spaced from 10⁻¹⁰
    /// (4 per decade) to the first of those; an interval is accepted when f at its midpoint in
    /// 1 − cos θ is within tolerance of the chord at every wavelength (the midpoint then becomes
    /// a knot too), and halved otherwise. An error if more than 2¹⁶ knots would be needed, or if
    /// f is negative, not finite, or zero at some wavelength.
    pub fn from_fn(
        wavelengths: Vec<f32>,
        f: impl Fn(f64, f64) -> f64,
        rel_tol: f64,
    ) -> Result<Self, PhaseError> {
        check_wavelengths(&wavelengths)?;
        if !(rel_tol > 0.0 && rel_tol < 1.0) {
            return Err(PhaseError::BadTolerance(rel_tol));
        }
        let nl = wavelengths.len();
        let sample = |x: f64| -> Result<Vec<f64>, PhaseError> {
            let v: Vec<f64> = wavelengths
                .iter()
                .map(|&l| f(f64::from(l), 1.0 - x))
                .collect();
            check_values("f(λ, cos θ)", &v)?;
            Ok(v)
        };
        // The initial grid, each knot an f32 value of x.
        let n_theta = 128;
        let mut init: Vec<f32> = (0..=n_theta)
            .map(|i| {
                let half = std::f64::consts::PI * i as f64 / (2 * n_theta) as f64;
                (2.0 * half.sin().powi(2)) as f32
            })
            .collect();
        let x1 = f64::from(init[1]);
        let mut e = 1e-10f64;
        while e < x1 {
            init.push(e as f32);
            e *= 10f64.powf(0.25);
        }
        init[n_theta] = 2.0;
        init.sort_by(f32::total_cmp);
        init.dedup();
        let mut xs: Vec<f64> = Vec::with_capacity(4 * init.len());
        let mut vs: Vec<Vec<f64>> = Vec::with_capacity(4 * init.len());
        let init_v = init
            .iter()
            .map(|&x| sample(f64::from(x)))
            .collect::<Result<Vec<_>, _>>()?;
        // Floors: 10⁻³ of each wavelength's mean of f over cos θ, on the initial grid.
        let floor: Vec<f64> = (0..nl)
            .map(|k| {
                let s: f64 = (1..init.len())
                    .map(|i| {
                        0.5 * f64::from(init[i] - init[i - 1]) * (init_v[i - 1][k] + init_v[i][k])
                    })
                    .sum();
                1e-3 * s / 2.0
            })
            .collect();
        xs.push(0.0);
        vs.push(init_v[0].clone());
        for (i, vb) in init_v.into_iter().enumerate().skip(1) {
            // Right ends still to reach, nearest last.
            let mut stack = vec![(f64::from(init[i]), vb)];
            while let Some((xb, vb)) = stack.last() {
                let (xa, va) = (xs[xs.len() - 1], &vs[vs.len() - 1]);
                let xm = f64::from((0.5 * (xa + xb)) as f32);
                if !(xm > xa && xm < *xb) {
                    let (xb, vb) = stack.pop().unwrap();
                    xs.push(xb);
                    vs.push(vb);
                    continue;
                }
                let vm = sample(xm)?;
                let fits = (0..nl)
                    .all(|k| (vm[k] - 0.5 * (va[k] + vb[k])).abs() <= rel_tol * (vm[k] + floor[k]));
                if fits {
                    let (xb, vb) = stack.pop().unwrap();
                    xs.push(xm);
                    vs.push(vm);
                    xs.push(xb);
                    vs.push(vb);
                } else {
                    stack.push((xm, vm));
                }
                if xs.len() + stack.len() > MAX_KNOTS {
                    return Err(PhaseError::Tolerance {
                        rel_tol,
                        max_knots: MAX_KNOTS,
                    });
                }
            }
        }
        let x: Vec<f32> = xs.iter().map(|&x| x as f32).collect();
        let rows: Vec<Vec<f64>> = (0..nl).map(|k| vs.iter().map(|v| v[k]).collect()).collect();
        Self::from_knots(wavelengths, x, &rows)
    }

    /// Normalises each row (values at the knots of x = 1 − cos θ).
    fn from_knots(
        wavelengths: Vec<f32>,
        x: Vec<f32>,
        rows: &[Vec<f64>],
    ) -> Result<Self, PhaseError> {
        let rows = rows
            .iter()
            .zip(&wavelengths)
            .map(|(v, &wavelength)| Row::new(&x, v).ok_or(PhaseError::ZeroIntegral { wavelength }))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SpectralTabulatedPhase {
            wavelengths,
            knots: Knots { x, inv_step: 0.0 },
            rows,
        })
    }

    /// The table's wavelengths (nm).
    pub fn wavelengths(&self) -> &[f32] {
        &self.wavelengths
    }

    /// The nodes cos θ, ascending from −1 to 1 (rounded to f32: see [`Self::one_minus_cos`]).
    pub fn cos_theta(&self) -> Vec<f32> {
        self.knots.x.iter().rev().map(|&x| 1.0 - x).collect()
    }

    /// The nodes as 1 − cos θ, ascending from 0 (forward) to 2, as stored.
    pub fn one_minus_cos(&self) -> &[f32] {
        &self.knots.x
    }

    /// The rows a, b around `lambda` and the weight t of b.
    #[inline]
    fn bracket(&self, lambda: f32) -> (usize, usize, f32) {
        let w = &self.wavelengths;
        let n = w.len();
        if !(lambda > w[0]) {
            return (0, 0, 0.0);
        }
        if lambda >= w[n - 1] {
            return (n - 1, n - 1, 0.0);
        }
        let b = w.partition_point(|&l| l <= lambda);
        let a = b - 1;
        (a, b, (lambda - w[a]) / (w[b] - w[a]))
    }

    /// p (sr⁻¹) at wavelength `lambda` in cell `i`, position `t`, of the knots.
    #[inline]
    fn value_at(&self, i: usize, t: f32, lambda: f32) -> f32 {
        let (a, b, w) = self.bracket(lambda);
        let (qa, qb) = (self.rows[a].at(i, t), self.rows[b].at(i, t));
        ((1.0 - w) * qa + w * qb) * INV_2PI
    }

    /// p (sr⁻¹) at each wavelength of `wl`, at x = 1 − cos θ.
    #[inline]
    fn eval_x(&self, x: f32, wl: &SampledWavelengths) -> SampledSpectrum {
        let (i, t) = self.knots.locate(x);
        SampledSpectrum::from_fn(|k| self.value_at(i, t, wl.lambda[k]))
    }

    /// p (sr⁻¹) at the hero wavelength of `wl`, at x = 1 − cos θ (the same arithmetic as
    /// [`Self::eval_x`]'s first entry, so the two agree exactly).
    #[inline]
    fn pdf_x(&self, x: f32, wl: &SampledWavelengths) -> f32 {
        let (i, t) = self.knots.locate(x);
        self.value_at(i, t, wl.lambda[0])
    }

    /// x = 1 − cos θ distributed as the mixture at `lambda`, from a uniform `u`.
    #[inline]
    fn sample_x(&self, u: f32, lambda: f32) -> f32 {
        let (a, b, t) = self.bracket(lambda);
        let (row, u) = if u < 1.0 - t {
            (a, u / (1.0 - t))
        } else {
            (b, (u - (1.0 - t)) / t)
        };
        self.rows[row].sample(&self.knots, u.min(ONE_MINUS_EPSILON))
    }

    /// p(cos θ) (sr⁻¹) at wavelength `lambda` (nm).
    pub fn eval(&self, lambda: f32, cos_theta: f32) -> f32 {
        let (i, t) = self.knots.locate(1.0 - cos_theta.clamp(-1.0, 1.0));
        self.value_at(i, t, lambda)
    }

    /// Mean cosine at wavelength `lambda` (nm), exact for the interpolated tables.
    pub fn mean_cosine(&self, lambda: f32) -> f32 {
        let (a, b, t) = self.bracket(lambda);
        (1.0 - t) * self.rows[a].mean_cosine + t * self.rows[b].mean_cosine
    }
}

/// Checks table wavelengths: at least one, finite, positive, strictly ascending.
fn check_wavelengths(w: &[f32]) -> Result<(), PhaseError> {
    if w.is_empty() {
        return Err(PhaseError::TooFew {
            what: "wavelengths",
            min: 1,
            got: 0,
        });
    }
    for (index, &l) in w.iter().enumerate() {
        let value = f64::from(l);
        if !l.is_finite() {
            return Err(PhaseError::NotFinite {
                what: "wavelengths",
                index,
                value,
            });
        }
        if !(l > 0.0) {
            return Err(PhaseError::BadWavelength(value));
        }
        if index > 0 && !(l > w[index - 1]) {
            return Err(PhaseError::NotAscending {
                what: "wavelengths",
                index,
                value,
            });
        }
    }
    Ok(())
}

impl PhaseFunction {
    /// p(wo, wi) at each wavelength of the path (sr⁻¹).
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let (x, y) = scattering_cosines(wo, wi);
        match self {
            PhaseFunction::Isotropic => SampledSpectrum::splat(INV_4PI),
            PhaseFunction::HenyeyGreenstein { g } => SampledSpectrum::splat(hg_xy(x, y, *g)),
            PhaseFunction::Rayleigh => SampledSpectrum::splat(rayleigh(0.5 * (y - x))),
            PhaseFunction::Tabulated(t) => SampledSpectrum::splat(t.value_x(x)),
            PhaseFunction::SpectralTabulated(t) => t.eval_x(x, wl),
        }
    }

    /// Density of [`Self::sample`] producing `wi` (the hero wavelength's p), equal to
    /// `eval(wo, wi, wl)[0]`.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, wl: &SampledWavelengths) -> f32 {
        match self {
            PhaseFunction::SpectralTabulated(t) => t.pdf_x(scattering_cosines(wo, wi).0, wl),
            _ => self.eval(wo, wi, wl).0[0],
        }
    }

    /// Samples a new direction for the hero wavelength (exactly: pdf = the hero's p).
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2, wl: &SampledWavelengths) -> Option<PhaseSample> {
        let d = -wo;
        let (x, y) = match self {
            PhaseFunction::Isotropic => (2.0 * u.x, 2.0 - 2.0 * u.x),
            PhaseFunction::HenyeyGreenstein { g } => hg_sample_xy(u.x, *g),
            PhaseFunction::Rayleigh => {
                let c = sample_rayleigh_cos(u.x);
                (1.0 - c, 1.0 + c)
            }
            PhaseFunction::Tabulated(t) => {
                let x = t.row.sample(&t.knots, u.x.min(ONE_MINUS_EPSILON));
                (x, 2.0 - x)
            }
            PhaseFunction::SpectralTabulated(t) => {
                let x = t.sample_x(u.x, wl.lambda[0]);
                (x, 2.0 - x)
            }
        };
        let wi = scatter_direction(d, x, y, u.y);
        let value = self.eval(wo, wi, wl);
        let pdf = value.0[0];
        (pdf > 0.0).then_some(PhaseSample { wi, value, pdf })
    }

    /// Mean cosine of the scattering angle at the hero wavelength (for diagnostics).
    pub fn mean_cosine(&self, wl: &SampledWavelengths) -> f32 {
        match self {
            PhaseFunction::Isotropic | PhaseFunction::Rayleigh => 0.0,
            PhaseFunction::HenyeyGreenstein { g } => *g,
            PhaseFunction::Tabulated(t) => t.mean_cosine(),
            PhaseFunction::SpectralTabulated(t) => t.mean_cosine(wl.lambda[0]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::sampling::tests::{assert_chi2, chi2_from, chi2_threshold, integrate_sphere};
    use glam::DVec3;
    use std::f64::consts::PI as PI64;

    fn wl(lambda: [f32; 4]) -> SampledWavelengths {
        SampledWavelengths {
            lambda,
            pdf: [1.0 / 470.0; 4],
        }
    }

    /// An incident direction away from every axis, so that frame mix-ups show.
    fn wo() -> Vec3 {
        Vec3::new(0.3, -0.5, 0.8).normalize()
    }

    /// HG in f64 from cos θ (Henyey & Greenstein 1941, eq. 4), the reference for the tables.
    fn hg64(mu: f64, g: f64) -> f64 {
        (1.0 - g * g) / (4.0 * PI64 * (1.0 + g * g - 2.0 * g * mu).powf(1.5))
    }

    /// A grid over the sphere around `axis`: φ uniform in `np` columns, and `nq` rows uniform in
    /// q = ln(1 + s/β)/ln(1 + 2/β) with s = 1 − cos(angle to the axis) ∈ [0, 2], so rows grow
    /// geometrically from width ≈ β in s at the axis to the antipode: a lobe of width β around
    /// the axis is resolved, and the whole sphere is covered.
    struct AxisGrid {
        axis: DVec3,
        t1: DVec3,
        t2: DVec3,
        beta: f64,
        k: f64,
        nq: usize,
        np: usize,
    }

    impl AxisGrid {
        fn new(axis: Vec3, beta: f64, nq: usize, np: usize) -> Self {
            let axis = axis.as_dvec3().normalize();
            let a = if axis.x.abs() > 0.9 {
                DVec3::Y
            } else {
                DVec3::X
            };
            let t1 = axis.cross(a).normalize();
            AxisGrid {
                axis,
                t1,
                t2: axis.cross(t1),
                beta,
                k: (1.0 + 2.0 / beta).ln(),
                nq,
                np,
            }
        }

        /// The direction at q, φ and ds/dq there (dω = ds dφ = (ds/dq) dq dφ).
        fn at(&self, q: f64, phi: f64) -> (Vec3, f64) {
            let s = (self.beta * (self.k * q).exp_m1()).min(2.0);
            let sin = (s * (2.0 - s)).max(0.0).sqrt();
            let d =
                self.t1 * (sin * phi.cos()) + self.t2 * (sin * phi.sin()) + self.axis * (1.0 - s);
            (d.as_vec3(), self.beta * self.k * (self.k * q).exp())
        }

        fn cell(&self, d: Vec3) -> usize {
            let d = d.as_dvec3();
            let s = 0.5 * (d - self.axis).length_squared();
            let q = (s / self.beta).ln_1p() / self.k;
            let phi = d.dot(self.t2).atan2(d.dot(self.t1)).rem_euclid(2.0 * PI64);
            let iq = ((q * self.nq as f64) as usize).min(self.nq - 1);
            let ip = ((phi / (2.0 * PI64) * self.np as f64) as usize).min(self.np - 1);
            iq * self.np + ip
        }

        /// ∫ f dω over cell (iq, ip) by the midpoint rule on sq × sp points, and whether the
        /// integrand varies there by more than 2 %.
        fn cell_integral(
            &self,
            f: &impl Fn(Vec3) -> f64,
            iq: usize,
            ip: usize,
            sq: usize,
            sp: usize,
        ) -> (f64, bool) {
            let (dq, dp) = (1.0 / self.nq as f64, 2.0 * PI64 / self.np as f64);
            let (mut acc, mut lo, mut hi) = (0.0, f64::INFINITY, 0.0f64);
            for a in 0..sq {
                let q = (iq as f64 + (a as f64 + 0.5) / sq as f64) * dq;
                for b in 0..sp {
                    let phi = (ip as f64 + (b as f64 + 0.5) / sp as f64) * dp;
                    let (d, jac) = self.at(q, phi);
                    let v = f(d) * jac;
                    acc += v;
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            let mean = acc / (sq * sp) as f64;
            (mean * dq * dp, hi - lo > 0.02 * hi)
        }

        fn integrate(&self, f: impl Fn(Vec3) -> f64) -> f64 {
            let mut acc = 0.0;
            for iq in 0..self.nq {
                for ip in 0..self.np {
                    acc += self.cell_integral(&f, iq, ip, 1, 1).0;
                }
            }
            acc
        }
    }

    /// Pearson's χ² of `sample` against `pdf` on an [`AxisGrid`] (40 × 12 cells, low-expectation
    /// cells pooled), `n` samples: returns (χ², dof).
    fn chi2_phase(
        p: &PhaseFunction,
        w: &SampledWavelengths,
        axis: Vec3,
        beta: f64,
        n: usize,
        seed: u64,
    ) -> (f64, usize) {
        let grid = AxisGrid::new(axis, beta, 40, 12);
        let wo = wo();
        let mut hist = vec![0f64; grid.nq * grid.np];
        let mut rng = Pcg32::new(seed, 5);
        for _ in 0..n {
            if let Some(s) = p.sample(wo, Vec2::new(rng.uniform(), rng.uniform()), w) {
                hist[grid.cell(s.wi)] += 1.0;
            }
        }
        let pdf = |d: Vec3| f64::from(p.pdf(wo, d, w));
        let mut expected = vec![0f64; grid.nq * grid.np];
        for iq in 0..grid.nq {
            for ip in 0..grid.np {
                let (mut e, varies) = grid.cell_integral(&pdf, iq, ip, 16, 4);
                if varies {
                    e = grid.cell_integral(&pdf, iq, ip, 256, 8).0;
                }
                expected[iq * grid.np + ip] = e * n as f64;
            }
        }
        chi2_from(&hist, &expected)
    }

    /// χ² at significance 10⁻⁴ with 10⁶ samples, binned around the lobe's axis: −wo (forward)
    /// or wo (backward), fine at scale β in 1 − cos θ.
    fn assert_chi2_phase(p: &PhaseFunction, w: &SampledWavelengths, forward: bool, beta: f64) {
        let axis = if forward { -wo() } else { wo() };
        let (chi2, dof) = chi2_phase(p, w, axis, beta, 1_000_000, 1);
        let thr = chi2_threshold(dof);
        assert!(
            dof > 100 && chi2 < thr,
            "{} at {:?}: χ² = {chi2:.1}, {dof} dof (threshold {thr:.1})",
            name(p),
            w.lambda
        );
    }

    /// A short name for messages (the tables' Debug output is long).
    fn name(p: &PhaseFunction) -> String {
        match p {
            PhaseFunction::Tabulated(t) => format!("Tabulated({} values)", t.knots.x.len()),
            PhaseFunction::SpectralTabulated(t) => format!(
                "SpectralTabulated({:?} nm, {} knots)",
                t.wavelengths,
                t.knots.x.len()
            ),
            p => format!("{p:?}"),
        }
    }

    /// (∫ p dω, ∫ cos θ p dω) over the sphere at wavelength index `k`, on a grid fine at scale β
    /// around the forward (or the backward) direction.
    fn moments(
        p: &PhaseFunction,
        w: &SampledWavelengths,
        k: usize,
        forward: bool,
        beta: f64,
    ) -> (f64, f64) {
        let wo = wo();
        let grid = AxisGrid::new(if forward { -wo } else { wo }, beta, 4000, 8);
        let f = |d: Vec3| f64::from(p.eval(wo, d, w).0[k]);
        let norm = grid.integrate(f);
        let mean = grid.integrate(|d| f(d) * f64::from(-wo.dot(d)));
        (norm, mean)
    }

    /// Normalisation, mean cosine against quadrature, pdf = eval at the hero, and the sample's
    /// value = eval, for wavelengths `w`.
    fn check_consistency(p: &PhaseFunction, w: &SampledWavelengths, forward: bool, beta: f64) {
        for k in 0..4 {
            let (norm, mean) = moments(p, w, k, forward, beta);
            assert!(
                (norm - 1.0).abs() < 1e-3,
                "{p:?} λ {}: ∫p = {norm}",
                w.lambda[k]
            );
            if k == 0 {
                let g = f64::from(p.mean_cosine(w));
                assert!(
                    (mean - g).abs() < 1e-3,
                    "{p:?}: ∫cos p = {mean}, mean_cosine {g}"
                );
            }
        }
        let wo = wo();
        let mut rng = Pcg32::new(9, 2);
        for _ in 0..2000 {
            let u = Vec2::new(rng.uniform(), rng.uniform());
            let s = p.sample(wo, u, w).expect("a sample");
            assert!((s.wi.length() - 1.0).abs() < 1e-5);
            assert_eq!(s.value, p.eval(wo, s.wi, w));
            assert_eq!(s.pdf, p.pdf(wo, s.wi, w));
            let d = crate::sampling::uniform_sphere(u);
            assert_eq!(p.pdf(wo, d, w), p.eval(wo, d, w).0[0]);
        }
    }

    fn hg(g: f32) -> PhaseFunction {
        PhaseFunction::HenyeyGreenstein { g }
    }

    /// A strongly asymmetric tabphase table: backward bump, forward rise.
    fn tab_values() -> Vec<f32> {
        (0..33)
            .map(|i| {
                let mu = -1.0 + 2.0 * i as f32 / 32.0;
                0.2 + 2.0 * (-((mu + 0.6) / 0.15).powi(2)).exp() + 3.0 * mu.max(0.0).powi(3)
            })
            .collect()
    }

    /// Two wavelengths with very different tables on one non-uniform grid: HG g = 0.9 at
    /// 450 nm, a backward lobe with a bump at 650 nm.
    fn two_row_table() -> SpectralTabulatedPhase {
        let n = 200;
        let mu: Vec<f64> = (0..n)
            .map(|i| (PI64 * (1.0 - i as f64 / (n - 1) as f64).powi(2)).cos())
            .collect();
        let mut v = Vec::new();
        for &m in &mu {
            v.push(hg64(m, 0.9));
        }
        for &m in &mu {
            v.push(1.0 + 4.0 * (1.0 - m).powi(3) + 6.0 * (-((m - 0.2) / 0.1).powi(2)).exp());
        }
        SpectralTabulatedPhase::new_f64(vec![450.0, 650.0], &mu, &v).unwrap()
    }

    /// HG with g(λ) from 0.99 at 400 nm to 0.6 at 700 nm, tabulated by `from_fn`.
    fn hg_table_varying() -> SpectralTabulatedPhase {
        let g = |l: f64| 0.99 - 0.39 * (l - 400.0) / 300.0;
        SpectralTabulatedPhase::from_fn(vec![400.0, 550.0, 700.0], |l, mu| hg64(mu, g(l)), 1e-3)
            .unwrap()
    }

    const W550: [f32; 4] = [550.0, 430.0, 610.0, 700.0];

    #[test]
    fn isotropic_and_rayleigh_chi2() {
        let w = wl(W550);
        for p in [PhaseFunction::Isotropic, PhaseFunction::Rayleigh] {
            assert_chi2_phase(&p, &w, true, 0.5);
            // And on the default (cos θ, φ) grid around z, with wo = −z.
            assert_chi2(
                |u| p.sample(-Vec3::Z, u, &w).map(|s| s.wi),
                |d| p.pdf(-Vec3::Z, d, &w),
            );
            check_consistency(&p, &w, true, 0.5);
        }
    }

    #[test]
    fn henyey_greenstein_chi2() {
        let w = wl(W550);
        for g in [-0.95f32, -0.5, 0.0, 0.3, 0.8, 0.95, 0.99] {
            let beta = (f64::from((1.0 - g.abs()).powi(2)) / 2.0).max(1e-5);
            assert_chi2_phase(&hg(g), &w, g >= 0.0, beta);
        }
    }

    #[test]
    fn henyey_greenstein_normalised_with_mean_g() {
        let w = wl(W550);
        for g in [-0.95f32, -0.5, 0.0, 0.3, 0.8, 0.95, 0.99] {
            let beta = (f64::from((1.0 - g.abs()).powi(2)) / 2.0).max(1e-5);
            check_consistency(&hg(g), &w, g >= 0.0, beta);
            let (_, mean) = moments(&hg(g), &w, 0, g >= 0.0, beta);
            assert!((mean - f64::from(g)).abs() < 1e-3, "g {g}: {mean}");
        }
    }

    #[test]
    fn henyey_greenstein_orientation_and_closed_form() {
        let w = wl(W550);
        let wo = wo();
        // g > 0 peaks at wi = −wo (forward), g < 0 at wi = wo.
        let p = hg(0.8);
        assert!(p.eval(wo, -wo, &w).0[0] > 100.0 * p.eval(wo, wo, &w).0[0]);
        let p = hg(-0.8);
        assert!(p.eval(wo, wo, &w).0[0] > 100.0 * p.eval(wo, -wo, &w).0[0]);
        let mut rng = Pcg32::new(4, 4);
        for g in [-0.95f32, -0.3, 0.0, 0.5, 0.99] {
            let p = hg(g);
            for _ in 0..200 {
                let d = crate::sampling::uniform_sphere(Vec2::new(rng.uniform(), rng.uniform()));
                let mu = f64::from(-wo.dot(d));
                let v = f64::from(p.eval(wo, d, &w).0[0]);
                let r = hg64(mu, f64::from(g));
                assert!((v - r).abs() < 1e-4 * r, "g {g} μ {mu}: {v} vs {r}");
            }
            // The stable inverse CDF agrees with the textbook form (pbrt-v4 eq. 11.12).
            for i in 0..100 {
                let u = (i as f32 + 0.5) / 100.0;
                let c = f64::from(sample_henyey_greenstein_cos(u, g));
                let (g, u) = (f64::from(g), f64::from(u));
                let r = if g.abs() < 1e-9 {
                    1.0 - 2.0 * u
                } else if g > 0.0 {
                    let s = (1.0 - g * g) / (1.0 + g - 2.0 * g * u);
                    (1.0 + g * g - s * s) / (2.0 * g)
                } else {
                    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
                    -(1.0 + g * g - s * s) / (-2.0 * g)
                };
                assert!((c - r).abs() < 1e-5, "g {g} u {u}: {c} vs {r}");
            }
        }
        // Forward sampling: the mean of cos θ over samples is g.
        let p = hg(0.9);
        let n = 200_000;
        let mut m = 0.0f64;
        for _ in 0..n {
            let s = p
                .sample(wo, Vec2::new(rng.uniform(), rng.uniform()), &w)
                .unwrap();
            m += f64::from(-wo.dot(s.wi));
        }
        assert!((m / n as f64 - 0.9).abs() < 3e-3, "{}", m / n as f64);
    }

    #[test]
    fn rayleigh_closed_form() {
        // Rayleigh 1871: p = 3/16π (1 + cos²θ); 3/16π at 90°, 3/8π forward and backward.
        let w = wl(W550);
        let wo = wo();
        let p = PhaseFunction::Rayleigh;
        let side = wo.cross(Vec3::X).normalize();
        assert!((p.eval(wo, side, &w).0[0] - 3.0 / (16.0 * PI)).abs() < 1e-7);
        assert!((p.eval(wo, -wo, &w).0[0] - 3.0 / (8.0 * PI)).abs() < 1e-7);
        assert!((p.eval(wo, wo, &w).0[0] - 3.0 / (8.0 * PI)).abs() < 1e-7);
        for i in 0..=20 {
            let c = -1.0 + i as f32 / 10.0;
            let d = direction_from_cos(-wo, c, 0.3);
            let r = 3.0 / (16.0 * PI64) * (1.0 + f64::from(c).powi(2));
            assert!((f64::from(p.eval(wo, d, &w).0[0]) - r).abs() < 1e-6);
        }
        // The cubic's root inverts the CDF F(μ) = ½ + ⅜ (μ + μ³/3).
        for i in 0..=100 {
            let u = i as f32 / 100.0;
            let m = f64::from(sample_rayleigh_cos(u));
            let f = 0.5 + 0.375 * (m + m * m * m / 3.0);
            assert!((f - f64::from(u)).abs() < 1e-6, "u {u}: F = {f}");
        }
        let n = integrate_sphere(|d| p.pdf(-Vec3::Z, d, &w));
        assert!((n - 1.0).abs() < 1e-3);
    }

    #[test]
    fn tabulated_chi2_and_consistency() {
        let w = wl(W550);
        let p = PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(tab_values()).unwrap()));
        assert_chi2_phase(&p, &w, true, 0.05);
        assert_chi2_phase(&p, &w, false, 0.05);
        check_consistency(&p, &w, true, 0.05);
        // Few values, strongly sloped (Mitsuba's own test table).
        let p =
            PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(vec![0.0, 0.5, 1.0]).unwrap()));
        assert_chi2_phase(&p, &w, true, 0.5);
        check_consistency(&p, &w, true, 0.5);
    }

    /// Mitsuba 3's tabphase orientation (src/phase/tabphase.cpp, tests/test_tabphase.py): the
    /// first value is cos θ = −1, backward scattering; the last is forward scattering.
    #[test]
    fn tabulated_follows_mitsuba_orientation() {
        let w = wl(W550);
        let wo = wo();
        // test_sample: values 0, 0.5, 1 (∫ over cos θ = 1): a forward direction has pdf 1/2π,
        // a backward one 0.
        let t = TabulatedPhase::new(vec![0.0, 0.5, 1.0]).unwrap();
        let p = PhaseFunction::Tabulated(Arc::new(t.clone()));
        assert!((p.eval(wo, -wo, &w).0[0] - 0.5 / PI).abs() < 1e-6);
        assert!(p.eval(wo, wo, &w).0[0] < 1e-6);
        assert!((t.eval(1.0) - 0.5 / PI).abs() < 1e-6 && t.eval(-1.0) == 0.0);
        // Samples go forward: E[cos θ] = 2π ∫ μ (1 + μ)/2 dμ / 2π = 1/3.
        assert!((t.mean_cosine() - 1.0 / 3.0).abs() < 1e-6);
        let mut rng = Pcg32::new(2, 2);
        let n = 100_000;
        let mut m = 0.0f64;
        for _ in 0..n {
            let s = p
                .sample(wo, Vec2::new(rng.uniform(), rng.uniform()), &w)
                .unwrap();
            m += f64::from(-wo.dot(s.wi));
        }
        assert!((m / n as f64 - 1.0 / 3.0).abs() < 5e-3, "{}", m / n as f64);
        // test_eval: values 0.5, 1, 1.5 give p = interp(cos θ)/∫/2π with cos θ = −wo·wi
        // (Mitsuba: −dot(mi.wi, wo) with mi.wi our wo, its wo our wi).
        let p =
            PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(vec![0.5, 1.0, 1.5]).unwrap()));
        for i in 0..=16 {
            let c = -1.0 + i as f32 / 8.0;
            let d = direction_from_cos(-wo, c, 0.7);
            let mu = f64::from(-wo.dot(d));
            let r = (1.0 + 0.5 * mu) / 2.0 / (2.0 * PI64);
            assert!((f64::from(p.eval(wo, d, &w).0[0]) - r).abs() < 1e-6, "{c}");
        }
        // A backward table (values falling from 1 to 0) has mean cosine −1/3.
        let t = TabulatedPhase::new(vec![1.0, 0.0]).unwrap();
        assert!((t.mean_cosine() + 1.0 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn tabulated_rejects_bad_tables() {
        assert!(matches!(
            TabulatedPhase::new(vec![1.0]),
            Err(PhaseError::TooFew { .. })
        ));
        assert!(matches!(
            TabulatedPhase::new(vec![1.0, -0.1, 2.0]),
            Err(PhaseError::Negative { index: 1, .. })
        ));
        assert!(matches!(
            TabulatedPhase::new(vec![1.0, 2.0, f32::NAN]),
            Err(PhaseError::NotFinite { index: 2, .. })
        ));
        assert!(matches!(
            TabulatedPhase::new(vec![0.0, 0.0]),
            Err(PhaseError::ZeroIntegral { .. })
        ));
    }

    #[test]
    fn spectral_two_rows_chi2_and_consistency() {
        let t = Arc::new(two_row_table());
        let p = PhaseFunction::SpectralTabulated(t.clone());
        // Hero between the table wavelengths (t = 0.35), at one of them, and beyond the end.
        for hero in [520.0f32, 450.0, 720.0] {
            let w = wl([hero, 600.0, 420.0, 660.0]);
            assert_chi2_phase(&p, &w, true, 5e-3);
            assert_chi2_phase(&p, &w, false, 0.05);
            check_consistency(&p, &w, true, 5e-3);
        }
        // Values per wavelength of the path: each λ interpolates the two tables.
        let w = wl([520.0, 450.0, 650.0, 550.0]);
        let wo = wo();
        let mut rng = Pcg32::new(6, 1);
        for _ in 0..500 {
            let d = crate::sampling::uniform_sphere(Vec2::new(rng.uniform(), rng.uniform()));
            let v = p.eval(wo, d, &w).0;
            let (i, s) = t.knots.locate(scattering_cosines(wo, d).0);
            let (a, b) = (t.value_at(i, s, 450.0), t.value_at(i, s, 650.0));
            // The tables themselves: HG g = 0.9 at 450 nm (to the grid's accuracy).
            let c = -wo.dot(d);
            let r = hg64(f64::from(c), 0.9) as f32;
            assert!(
                (t.eval(450.0, c) - r).abs() < 2e-3 * r,
                "{c}: {} vs {r}",
                t.eval(450.0, c)
            );
            assert!((v[1] - a).abs() <= 1e-5 * a.max(1e-3));
            assert!((v[2] - b).abs() <= 1e-5 * b.max(1e-3));
            let m = 0.5 * (a + b);
            assert!((v[3] - m).abs() <= 1e-5 * m.max(1e-3));
            let m = 0.65 * a + 0.35 * b;
            assert!((v[0] - m).abs() <= 1e-5 * m.max(1e-3));
        }
        // The 450 nm row is HG g = 0.9 on a grid fine near θ = 0.
        assert!(
            (t.mean_cosine(450.0) - 0.9).abs() < 2e-3,
            "{}",
            t.mean_cosine(450.0)
        );
        assert!(t.mean_cosine(650.0) < -0.3);
    }

    #[test]
    fn spectral_from_fn_hg_chi2() {
        // HG g = 0.99 at both wavelengths: the forward peak of width ~10⁻⁴ in 1 − cos θ.
        let t = SpectralTabulatedPhase::from_fn(vec![400.0, 700.0], |_, mu| hg64(mu, 0.99), 1e-3)
            .unwrap();
        let p = PhaseFunction::SpectralTabulated(Arc::new(t));
        let w = wl(W550);
        assert_chi2_phase(&p, &w, true, 5e-5);
        check_consistency(&p, &w, true, 5e-5);
        // g varying with λ, hero between table wavelengths.
        let p = PhaseFunction::SpectralTabulated(Arc::new(hg_table_varying()));
        for hero in [470.0f32, 640.0] {
            let w = wl([hero, 400.0, 550.0, 700.0]);
            assert_chi2_phase(&p, &w, true, 5e-5);
            check_consistency(&p, &w, true, 5e-5);
        }
    }

    #[test]
    fn spectral_from_fn_resolves_forward_peaks() {
        let gs = [0.995f64, 0.95, 0.5, -0.7];
        let t = SpectralTabulatedPhase::from_fn(
            vec![400.0, 500.0, 600.0, 700.0],
            |l, mu| 3.0 * hg64(mu, gs[((l - 400.0) / 100.0).round() as usize]),
            1e-3,
        )
        .unwrap();
        let p = PhaseFunction::SpectralTabulated(Arc::new(t.clone()));
        let w = wl([400.0, 500.0, 600.0, 700.0]);
        for (k, &g) in gs.iter().enumerate() {
            let lambda = w.lambda[k];
            let gt = f64::from(t.mean_cosine(lambda));
            assert!((gt - g).abs() < 1e-3, "g {g}: table {gt}");
            let (norm, mean) = moments(&p, &w, k, g >= 0.0, 1e-5);
            assert!((norm - 1.0).abs() < 1e-3, "g {g}: ∫p = {norm}");
            assert!((mean - g).abs() < 1e-3, "g {g}: ∫cos p = {mean}");
            // Within the tolerance of HG everywhere, including inside the peak.
            for i in 0..400 {
                let x = 2.0 * 10f64.powf(-9.0 + 9.0 * i as f64 / 399.0);
                let mu = 1.0 - x;
                let (i_, s) = t.knots.locate(x as f32);
                let v = f64::from(t.value_at(i_, s, lambda));
                let r = hg64(mu, g);
                assert!((v - r).abs() < 3e-3 * r, "g {g} 1−μ {x:e}: {v} vs {r}");
            }
        }
        assert!(
            t.one_minus_cos().len() < 5000,
            "{} knots",
            t.one_minus_cos().len()
        );
        assert!(t.one_minus_cos()[1] < 1e-8);
        let c = t.cos_theta();
        assert_eq!((c[0], c[c.len() - 1]), (-1.0, 1.0));
    }

    #[test]
    fn spectral_from_fn_follows_ripples() {
        // A forward peak with Mie-like ripples in θ whose period depends on λ.
        let f = |l: f64, mu: f64| {
            let th = mu.clamp(-1.0, 1.0).acos();
            hg64(mu, 0.95) * (1.0 + 0.5 * (th * 6e4 / l).sin().powi(2))
        };
        let t = SpectralTabulatedPhase::from_fn(vec![400.0, 600.0, 800.0], f, 1e-3).unwrap();
        let mut rng = Pcg32::new(8, 3);
        for &l in &[400.0f32, 600.0, 800.0] {
            for _ in 0..2000 {
                let mu = 1.0 - 2.0 * f64::from(rng.uniform()).powi(3);
                let v = f64::from(t.eval(l, mu as f32));
                // Against f renormalised with the table's normalisation at one node.
                let scale = f64::from(t.eval(l, 1.0)) / f(f64::from(l), 1.0);
                let r = f(f64::from(l), f64::from(mu as f32)) * scale;
                assert!((v - r).abs() < 1e-2 * r, "λ {l} μ {mu}: {v} vs {r}");
            }
        }
        assert!(
            t.one_minus_cos().len() < 20_000,
            "{} knots",
            t.one_minus_cos().len()
        );
    }

    #[test]
    fn spectral_rejects_bad_tables() {
        let mu = vec![-1.0, 0.0, 1.0];
        let ok = SpectralTabulatedPhase::new(vec![500.0], mu.clone(), vec![1.0, 1.0, 1.0]);
        assert!(ok.is_ok());
        let e = |w: Vec<f32>, m: Vec<f32>, v: Vec<f32>| {
            SpectralTabulatedPhase::new(w, m, v).unwrap_err()
        };
        assert!(matches!(
            e(vec![], mu.clone(), vec![]),
            PhaseError::TooFew { .. }
        ));
        assert!(matches!(
            e(vec![600.0, 500.0], mu.clone(), vec![1.0; 6]),
            PhaseError::NotAscending {
                what: "wavelengths",
                ..
            }
        ));
        assert!(matches!(
            e(vec![500.0], vec![-1.0, 0.5, 0.2, 1.0], vec![1.0; 4]),
            PhaseError::NotAscending {
                what: "cos_theta",
                index: 2,
                ..
            }
        ));
        assert!(matches!(
            e(vec![500.0], vec![-1.0, 0.9], vec![1.0; 2]),
            PhaseError::BadRange { .. }
        ));
        assert!(matches!(
            e(vec![500.0, 600.0], mu.clone(), vec![1.0; 5]),
            PhaseError::SizeMismatch { .. }
        ));
        assert!(matches!(
            e(vec![500.0, 600.0], mu.clone(), vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0]),
            PhaseError::ZeroIntegral { wavelength } if wavelength == 600.0
        ));
        assert!(matches!(
            e(vec![500.0], mu.clone(), vec![1.0, -1.0, 1.0]),
            PhaseError::Negative { .. }
        ));
        assert!(matches!(
            e(vec![-5.0], mu.clone(), vec![1.0; 3]),
            PhaseError::BadWavelength(_)
        ));
        // Nodes 1e-8 apart at cos θ = 1 survive in f64 and collapse in f32.
        let mu64 = [-1.0, 0.0, 1.0 - 1e-8, 1.0];
        assert!(SpectralTabulatedPhase::new_f64(vec![500.0], &mu64, &[1.0; 4]).is_ok());
        assert!(matches!(
            SpectralTabulatedPhase::from_fn(vec![500.0], |_, mu| mu, 1e-3),
            Err(PhaseError::Negative { .. })
        ));
        assert!(matches!(
            SpectralTabulatedPhase::from_fn(vec![500.0], |_, _| 1.0, 0.0),
            Err(PhaseError::BadTolerance(_))
        ));
    }
}
