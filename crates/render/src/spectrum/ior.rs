//! Indices of refraction of dielectrics: Mitsuba 3's named constants and dispersion laws.

use super::{SampledWavelengths, Spectrum, N_WAVELENGTHS};

/// Mitsuba 3's named indices (`include/mitsuba/render/ior.h`, values mostly from Hecht,
/// *Optics*, 4th ed., at ~589 nm and 0–20 °C), in its order.
const NAMED_IORS: [(&str, f32); 23] = [
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of refraction of a material named as in Mitsuba 3 (`int_ior="water"`), case
/// insensitive; `None` for an unknown name. Named indices are constants (no dispersion).
pub fn named_ior(name: &str) -> Option<f32> {
    let lower = name.trim().to_ascii_lowercase();
    NAMED_IORS
        .iter()
        .find(|(n, _)| *n == lower)
        .map(|&(_, v)| v)
}

/// The names [`named_ior`] accepts, for error messages.
pub fn named_ior_names() -> impl Iterator<Item = &'static str> {
    NAMED_IORS.iter().map(|(n, _)| *n)
}

/// A real index of refraction as a function of wavelength.
#[derive(Clone, Debug, PartialEq)]
pub enum IorSpec {
    /// The same index at every wavelength.
    Constant(f32),
    /// A tabulated or otherwise given spectrum n(λ), λ in nm.
    Spectrum(Spectrum),
    /// Cauchy's law n(λ) = a + b / λ², with λ in µm and `b` in µm².
    Cauchy {
        /// Constant term.
        a: f32,
        /// Coefficient of λ⁻², µm².
        b: f32,
    },
    /// Sellmeier's law n²(λ) = 1 + Σᵢ bᵢ λ² / (λ² − cᵢ), with λ in µm and `c` in µm²
    /// (the form of the Schott and Malitson coefficient tables).
    Sellmeier {
        /// Dimensionless oscillator strengths.
        b: [f32; 3],
        /// Resonance wavelengths squared, µm².
        c: [f32; 3],
    },
}

impl IorSpec {
    /// A named Mitsuba material (see [`named_ior`]) as a constant index.
    pub fn named(name: &str) -> Option<IorSpec> {
        named_ior(name).map(IorSpec::Constant)
    }

    /// The index at `lambda` nm.
    #[inline]
    pub fn eval(&self, lambda: f32) -> f32 {
        match self {
            IorSpec::Constant(n) => *n,
            IorSpec::Spectrum(s) => s.eval(lambda),
            IorSpec::Cauchy { a, b } => {
                let l = lambda * 1e-3;
                a + b / (l * l)
            }
            IorSpec::Sellmeier { b, c } => {
                let l2 = (lambda * 1e-3) * (lambda * 1e-3);
                let mut n2 = 1.0;
                for i in 0..3 {
                    n2 += b[i] * l2 / (l2 - c[i]);
                }
                n2.max(0.0).sqrt()
            }
        }
    }

    /// The index at each wavelength of a path.
    #[inline]
    pub fn sample(&self, wl: &SampledWavelengths) -> [f32; N_WAVELENGTHS] {
        match self {
            IorSpec::Constant(n) => [*n; N_WAVELENGTHS],
            _ => wl.lambda.map(|l| self.eval(l)),
        }
    }

    /// True when the index varies with wavelength, so refraction directions do too.
    #[inline]
    pub fn is_dispersive(&self) -> bool {
        match self {
            IorSpec::Constant(_) | IorSpec::Spectrum(Spectrum::Constant(_)) => false,
            IorSpec::Cauchy { b, .. } => *b != 0.0,
            _ => true,
        }
    }
}

impl From<f32> for IorSpec {
    fn from(n: f32) -> Self {
        IorSpec::Constant(n)
    }
}

/// Relative index η = int/ext of an interface whose sides may disperse.
#[derive(Clone, Debug, PartialEq)]
pub struct RelativeIor {
    /// Index of the interior (the side the normal points away from).
    pub int_ior: IorSpec,
    /// Index of the exterior (the side the normal points to).
    pub ext_ior: IorSpec,
}

impl RelativeIor {
    /// True when either side disperses.
    pub fn is_dispersive(&self) -> bool {
        self.int_ior.is_dispersive() || self.ext_ior.is_dispersive()
    }
    /// η at `lambda` nm.
    #[inline]
    pub fn at(&self, lambda: f32) -> f32 {
        self.int_ior.eval(lambda) / self.ext_ior.eval(lambda)
    }
    /// η at the hero wavelength.
    #[inline]
    pub fn hero(&self, wl: &SampledWavelengths) -> f32 {
        match (&self.int_ior, &self.ext_ior) {
            (IorSpec::Constant(i), IorSpec::Constant(e)) => i / e,
            _ => self.at(wl.hero()),
        }
    }
    /// η for a sampled event: at a dispersive interface the direction depends on λ, so only
    /// the hero wavelength survives (pbrt-v4's `TerminateSecondary`).
    #[inline]
    pub fn for_sampling(&self, wl: &mut SampledWavelengths) -> f32 {
        if self.is_dispersive() {
            wl.terminate_secondary();
        }
        self.hero(wl)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_values_are_mitsubas() {
        assert_eq!(named_ior("bk7"), Some(1.5046));
        assert_eq!(named_ior("Water Ice"), Some(1.31));
        assert_eq!(named_ior("air"), Some(1.000277));
        assert_eq!(named_ior("polypropylene"), Some(1.49));
        assert_eq!(named_ior("diamond"), Some(2.419));
        assert_eq!(named_ior("unobtainium"), None);
        assert_eq!(named_ior_names().count(), 23);
        // The rounded list of MITSUBA-XML.md agrees to the digits it gives.
        for (name, v) in [("helium", 1.00004), ("hydrogen", 1.00013), ("air", 1.00028)] {
            assert!((named_ior(name).unwrap() - v).abs() < 5e-6, "{name}");
        }
    }

    /// Schott N-BK7 datasheet: B = (1.03961212, 0.231792344, 1.01046945),
    /// C = (0.00600069867, 0.0200179144, 103.560653) µm²; n_d(587.56 nm) = 1.5168,
    /// n_F(486.13 nm) = 1.5224, n_C(656.27 nm) = 1.5143.
    #[test]
    fn bk7_sellmeier_matches_schott() {
        let bk7 = IorSpec::Sellmeier {
            b: [1.03961212, 0.231792344, 1.01046945],
            c: [0.00600069867, 0.0200179144, 103.560653],
        };
        assert!(bk7.is_dispersive());
        assert!((bk7.eval(587.56) - 1.5168).abs() < 1e-4);
        assert!((bk7.eval(486.13) - 1.5224).abs() < 1e-4);
        assert!((bk7.eval(656.27) - 1.5143).abs() < 1e-4);
    }

    /// Malitson 1965 (fused silica): B = (0.6961663, 0.4079426, 0.8974794),
    /// C = (0.0684043², 0.1162414², 9.896161²) µm²; n(587.6 nm) = 1.4585.
    #[test]
    fn fused_silica_sellmeier_matches_malitson() {
        let s = IorSpec::Sellmeier {
            b: [0.6961663, 0.4079426, 0.8974794],
            c: [
                0.0684043f32.powi(2),
                0.1162414f32.powi(2),
                9.896161f32.powi(2),
            ],
        };
        assert!((s.eval(587.6) - 1.4585).abs() < 1e-4);
    }

    #[test]
    fn cauchy_and_constants() {
        // n = a + b/λ² with λ = 0.5 µm: 1.5 + 0.01/0.25 = 1.54.
        let c = IorSpec::Cauchy { a: 1.5, b: 0.01 };
        assert!((c.eval(500.0) - 1.54).abs() < 1e-6);
        assert!(c.eval(400.0) > c.eval(700.0), "normal dispersion");
        assert!(!IorSpec::Constant(1.33).is_dispersive());
        assert!(!IorSpec::Spectrum(Spectrum::Constant(1.33)).is_dispersive());
        assert_eq!(IorSpec::named("water"), Some(IorSpec::Constant(1.333)));
        let wl = SampledWavelengths::sample_visible(0.2);
        let n = c.sample(&wl);
        assert_eq!(n[2], c.eval(wl.lambda[2]));
    }
}
