//! Planned in-place inverse 2-D FFTs of N × N complex grids: row FFTs, a blocked transpose, row
//! FFTs again. No allocation after construction.

use crate::par::{for_each_chunk, for_each_chunk_with, threads};
use num_complex::Complex32;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// A planned inverse 2-D FFT of size n × n with its scratch space.
pub(crate) struct Fft2 {
    n: usize,
    fft: Arc<dyn Fft<f32>>,
    rows_per_block: usize,
    scratch: Vec<Vec<Complex32>>,
    transposed: Vec<Complex32>,
}

impl Fft2 {
    pub(crate) fn new(n: usize) -> Self {
        let fft = FftPlanner::new().plan_fft_inverse(n);
        let blocks = (threads() * 4).min(n).max(1);
        let rows_per_block = n.div_ceil(blocks);
        let scratch = (0..blocks)
            .map(|_| vec![Complex32::default(); fft.get_inplace_scratch_len()])
            .collect();
        Self {
            n,
            fft,
            rows_per_block,
            scratch,
            transposed: vec![Complex32::default(); n * n],
        }
    }

    /// Unnormalised inverse transform a(j, l) = Σ_{m,p} A(m, p) e^{+2πi (m j + p l)/n} of a grid
    /// stored as `grid[m * n + p]` (row m); the result is stored as `grid[l * n + j]`, i.e.
    /// transposed, so that filling rows by the first index yields rows of the second.
    pub(crate) fn inverse_transposed(&mut self, grid: &mut Vec<Complex32>) {
        let n = self.n;
        assert_eq!(grid.len(), n * n);
        self.rows(grid);
        transpose(grid, &mut self.transposed, n);
        self.rows_of_transposed();
        // The result now lives in `transposed`; swap the buffers instead of copying.
        std::mem::swap(grid, &mut self.transposed);
    }

    fn rows(&mut self, grid: &mut [Complex32]) {
        let fft = &self.fft;
        for_each_chunk_with(
            grid,
            self.rows_per_block * self.n,
            &mut self.scratch,
            |c, s| fft.process_with_scratch(c, s),
        );
    }

    fn rows_of_transposed(&mut self) {
        let fft = &self.fft;
        let t = &mut self.transposed;
        for_each_chunk_with(
            t,
            self.rows_per_block * self.n,
            &mut self.scratch,
            |c, s| fft.process_with_scratch(c, s),
        );
    }
}

/// dst[i * n + j] = src[j * n + i], in blocks of 16 rows.
fn transpose(src: &[Complex32], dst: &mut [Complex32], n: usize) {
    const B: usize = 16;
    let rows = B.min(n);
    for_each_chunk(dst, rows * n, |bi, chunk| {
        let i0 = bi * rows;
        let nr = chunk.len() / n;
        for j0 in (0..n).step_by(B) {
            for j in j0..(j0 + B).min(n) {
                let s = &src[j * n + i0..j * n + i0 + nr];
                for (r, v) in s.iter().enumerate() {
                    chunk[r * n + j] = *v;
                }
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_direct_dft() {
        let n = 8;
        let a: Vec<Complex32> = (0..n * n)
            .map(|i| Complex32::new((i as f32 * 0.37).sin(), (i as f32).cos()))
            .collect();
        let mut g = a.clone();
        Fft2::new(n).inverse_transposed(&mut g);
        for l in 0..n {
            for j in 0..n {
                let mut s = num_complex::Complex64::default();
                for m in 0..n {
                    for p in 0..n {
                        let ph = std::f64::consts::TAU * ((m * j + p * l) as f64) / n as f64;
                        let v = a[m * n + p];
                        s += num_complex::Complex64::new(v.re as f64, v.im as f64)
                            * num_complex::Complex64::from_polar(1.0, ph);
                    }
                }
                let got = g[l * n + j];
                assert!((got.re as f64 - s.re).abs() < 1e-4 && (got.im as f64 - s.im).abs() < 1e-4);
            }
        }
    }
}
