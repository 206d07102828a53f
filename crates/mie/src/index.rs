//! Refractive indices as plain data: a constant or a table over wavelength.

use num_complex::Complex64 as C64;

/// A complex refractive index n + i k (k ≥ 0 absorbs), constant or tabulated over vacuum
/// wavelength in nanometres and interpolated linearly (clamped at the ends).
#[derive(Clone, Debug, PartialEq)]
pub enum RefractiveIndex {
    /// The same index at every wavelength.
    Constant(C64),
    /// Tabulated: ascending `wavelength_nm` with real parts `n` and imaginary parts `k`.
    Table {
        /// Vacuum wavelengths (nm), ascending.
        wavelength_nm: Vec<f64>,
        /// Real part at each wavelength.
        n: Vec<f64>,
        /// Imaginary part (absorption index, ≥ 0) at each wavelength.
        k: Vec<f64>,
    },
}

impl RefractiveIndex {
    /// The index at vacuum wavelength `wavelength_nm` (nm).
    pub fn at(&self, wavelength_nm: f64) -> C64 {
        match self {
            RefractiveIndex::Constant(c) => *c,
            RefractiveIndex::Table {
                wavelength_nm: w,
                n,
                k,
            } => {
                let i = w
                    .partition_point(|&x| x <= wavelength_nm)
                    .clamp(1, w.len().max(2) - 1)
                    - 1;
                if w.len() == 1 {
                    return C64::new(n[0], k[0]);
                }
                let t = ((wavelength_nm - w[i]) / (w[i + 1] - w[i])).clamp(0.0, 1.0);
                C64::new(n[i] + t * (n[i + 1] - n[i]), k[i] + t * (k[i + 1] - k[i]))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_clamps() {
        let t = RefractiveIndex::Table {
            wavelength_nm: vec![400.0, 500.0],
            n: vec![1.3, 1.4],
            k: vec![0.0, 1e-3],
        };
        assert!((t.at(450.0) - C64::new(1.35, 5e-4)).norm() < 1e-12);
        assert_eq!(t.at(300.0), C64::new(1.3, 0.0));
        assert_eq!(t.at(900.0), C64::new(1.4, 1e-3));
    }
}
