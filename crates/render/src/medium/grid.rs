//! Heterogeneous media from voxel grids (Mitsuba's `heterogeneous` with `gridvolume` and
//! `constvolume`), with a coarse grid of majorants traversed by a 3-D DDA so that free-flight
//! sampling takes few null collisions in sparse regions (pbrt-v4's `DDAMajorantIterator`).

use super::{MajorantSegment, PhaseFunction};
use crate::geometry::{Ray, Transform};
use crate::spectrum::rgb2spec::sigmoid_polynomial4;
use crate::spectrum::{unbounded_coeffs, SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{UVec3, Vec3, Vec4};
use std::sync::Arc;

/// Why a voxel grid cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GridError {
    #[error("grid resolution {0}×{1}×{2} has a zero side")]
    ZeroResolution(u32, u32, u32),
    #[error("grid has {got} values but {x}×{y}×{z}×{channels} were expected")]
    WrongLength {
        got: usize,
        x: u32,
        y: u32,
        z: u32,
        channels: u32,
    },
    #[error("grid has {0} channels; 1 or 3 are supported")]
    Channels(u32),
    #[error("grid value {value} at voxel ({x}, {y}, {z}) is {what}")]
    BadValue {
        value: f32,
        x: u32,
        y: u32,
        z: u32,
        what: &'static str,
    },
}

/// Mitsuba's `wrap_mode` of a `gridvolume`: how voxel indices outside the grid are mapped
/// back into it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridWrap {
    /// The edge voxel (Mitsuba's default).
    Clamp,
    /// The grid tiles space.
    Repeat,
    /// The grid reflected in every other tile.
    Mirror,
}

impl GridWrap {
    /// Index `i` wrapped into 0..n.
    #[inline]
    fn index(self, i: i32, n: i32) -> u32 {
        (match self {
            GridWrap::Clamp => i.clamp(0, n - 1),
            GridWrap::Repeat => i.rem_euclid(n),
            GridWrap::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m >= n {
                    2 * n - 1 - m
                } else {
                    m
                }
            }
        }) as u32
    }
}

/// Voxel data over the unit cube, placed in the world by `to_world`; values sit at voxel
/// centres and are interpolated trilinearly (or taken from the nearest voxel), indices
/// outside the grid wrapped as Mitsuba 3's `gridvolume`; without a wrap mode, zero outside
/// the unit cube (an extinction grid, whose box is the medium's extent).
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeGrid {
    res: UVec3,
    channels: u32,
    /// `data[((z·ny + y)·nx + x)·channels + c]`.
    data: Vec<f32>,
    to_world: Transform,
    nearest: bool,
    max: f32,
    wrap: Option<GridWrap>,
    /// For three-channel grids, each voxel's spectrum as Mitsuba 3's spectral `gridvolume`
    /// stores it at load time: the sigmoid coefficients of rgb/(2·max rgb) and the scale
    /// 2·max rgb, `[c0, c1, c2, scale]` in the voxel order of `data`.
    spectral: Vec<[f32; 4]>,
}

impl VolumeGrid {
    /// A grid of `res` voxels with `channels` (1 or 3) values each; values must be finite and
    /// non-negative.
    pub fn new(
        res: UVec3,
        channels: u32,
        data: Vec<f32>,
        to_world: Transform,
        nearest: bool,
    ) -> Result<Self, GridError> {
        if res.min_element() == 0 {
            return Err(GridError::ZeroResolution(res.x, res.y, res.z));
        }
        if channels != 1 && channels != 3 {
            return Err(GridError::Channels(channels));
        }
        let n = res.x as usize * res.y as usize * res.z as usize * channels as usize;
        if data.len() != n {
            return Err(GridError::WrongLength {
                got: data.len(),
                x: res.x,
                y: res.y,
                z: res.z,
                channels,
            });
        }
        let mut max = 0.0f32;
        for (i, &v) in data.iter().enumerate() {
            if !v.is_finite() || v < 0.0 {
                let voxel = (i / channels as usize) as u32;
                return Err(GridError::BadValue {
                    value: v,
                    x: voxel % res.x,
                    y: (voxel / res.x) % res.y,
                    z: voxel / (res.x * res.y),
                    what: if v.is_finite() {
                        "negative"
                    } else {
                        "not finite"
                    },
                });
            }
            max = max.max(v);
        }
        let spectral = if channels == 3 {
            data.chunks_exact(3)
                .map(|c| {
                    let (k, scale) = unbounded_coeffs([c[0], c[1], c[2]]);
                    [k[0], k[1], k[2], scale]
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            res,
            channels,
            data,
            to_world,
            nearest,
            max,
            wrap: None,
            spectral,
        })
    }

    /// The same grid answering lookups outside its unit cube by `wrap` (Mitsuba's
    /// `wrap_mode`) instead of with zero.
    pub fn with_wrap(mut self, wrap: GridWrap) -> Self {
        self.wrap = Some(wrap);
        self
    }

    /// Number of channels (1 or 3).
    pub fn channels(&self) -> u32 {
        self.channels
    }
    /// Voxel counts along x, y, z.
    pub fn resolution(&self) -> UVec3 {
        self.res
    }
    /// Largest value in the grid.
    pub fn max_value(&self) -> f32 {
        self.max
    }
    /// Local (unit cube) → world transform.
    pub fn to_world(&self) -> &Transform {
        &self.to_world
    }

    #[inline]
    fn voxel(&self, x: u32, y: u32, z: u32) -> [f32; 3] {
        let i = (((z * self.res.y + y) * self.res.x + x) * self.channels) as usize;
        if self.channels == 1 {
            [self.data[i]; 3]
        } else {
            [self.data[i], self.data[i + 1], self.data[i + 2]]
        }
    }

    /// The voxels a lookup at local point `p` blends and their weights: one voxel (weight 1)
    /// for nearest filtering, else the eight around `p` (trilinear, voxel centres at
    /// (i + ½)/n), indices wrapped by the grid's wrap mode; `None` where the lookup is zero
    /// (outside the unit cube without a wrap mode, or a non-finite point).
    #[inline]
    fn corners(&self, p: Vec3) -> Option<[(usize, f32); 8]> {
        let wrap = match self.wrap {
            Some(w) => w,
            None if p.cmpge(Vec3::ZERO).all() && p.cmple(Vec3::ONE).all() => GridWrap::Clamp,
            None => return None,
        };
        if !p.is_finite() {
            return None;
        }
        let r = self.res.as_vec3();
        let n = self.res.as_ivec3();
        let index = |x: i32, y: i32, z: i32| {
            let (x, y, z) = (wrap.index(x, n.x), wrap.index(y, n.y), wrap.index(z, n.z));
            ((z * self.res.y + y) * self.res.x + x) as usize
        };
        if self.nearest {
            let i = (p * r).floor().as_ivec3();
            let mut c = [(0usize, 0.0f32); 8];
            c[0] = (index(i.x, i.y, i.z), 1.0);
            return Some(c);
        }
        let q = p * r - Vec3::splat(0.5);
        let qf = q.floor();
        let f = q - qf;
        let i0 = qf.as_ivec3();
        let i1 = i0 + glam::IVec3::ONE;
        let g = Vec3::ONE - f;
        Some([
            (index(i0.x, i0.y, i0.z), g.x * g.y * g.z),
            (index(i1.x, i0.y, i0.z), f.x * g.y * g.z),
            (index(i0.x, i1.y, i0.z), g.x * f.y * g.z),
            (index(i1.x, i1.y, i0.z), f.x * f.y * g.z),
            (index(i0.x, i0.y, i1.z), g.x * g.y * f.z),
            (index(i1.x, i0.y, i1.z), f.x * g.y * f.z),
            (index(i0.x, i1.y, i1.z), g.x * f.y * f.z),
            (index(i1.x, i1.y, i1.z), f.x * f.y * f.z),
        ])
    }

    /// The value at a point in the grid's local space (channel 0 repeated for 1-channel
    /// grids): inside the unit cube, or outside it by the grid's wrap mode (zero without one).
    #[inline]
    pub fn lookup_local(&self, p: Vec3) -> [f32; 3] {
        let Some(corners) = self.corners(p) else {
            return [0.0; 3];
        };
        let c = self.channels as usize;
        let mut out = [0.0f32; 3];
        for (i, w) in corners {
            if w > 0.0 {
                for (k, o) in out.iter_mut().enumerate() {
                    *o += w * self.data[i * c + k.min(c - 1)];
                }
            }
        }
        out
    }

    /// The spectrum at a point in the grid's local space, as Mitsuba 3's spectral
    /// `gridvolume` (`interpolate_spectral`) computes it: channel 0 for 1-channel grids; for
    /// RGB grids, each corner voxel's stored spectrum (the sigmoid of rgb/(2·max rgb)) and,
    /// separately, its scale 2·max rgb are interpolated with the same weights and the two
    /// results multiplied. This is not the upsampling of the interpolated RGB: where the
    /// corners' maxima differ the two disagree, and a saturated voxel's spectrum can exceed its
    /// largest RGB component (up to twice it), which Mitsuba keeps.
    #[inline]
    pub fn spectrum_local(&self, p: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        if self.channels == 1 {
            return SampledSpectrum::splat(self.lookup_local(p)[0]);
        }
        let Some(corners) = self.corners(p) else {
            return SampledSpectrum::zero();
        };
        let lambda = Vec4::from_array(wl.lambda);
        let mut spectrum = Vec4::ZERO;
        let mut scale = 0.0f32;
        for (i, w) in corners {
            if w > 0.0 {
                let v = self.spectral[i];
                spectrum += w * sigmoid_polynomial4([v[0], v[1], v[2]], lambda);
                scale += w * v[3];
            }
        }
        SampledSpectrum((spectrum * scale).to_array())
    }

    /// The value at a world-space point.
    #[inline]
    pub fn lookup(&self, p: Vec3) -> [f32; 3] {
        self.lookup_local(self.to_world.inv.transform_point3(p))
    }

    /// Largest value that trilinear interpolation can produce anywhere in the local box
    /// [lo, hi] (the voxels whose support overlaps it).
    fn max_in(&self, lo: Vec3, hi: Vec3) -> f32 {
        let r = self.res.as_vec3();
        let max = self.res.as_ivec3() - glam::IVec3::ONE;
        let a = ((lo * r - Vec3::splat(0.5)).floor().as_ivec3()).clamp(glam::IVec3::ZERO, max);
        let b = ((hi * r + Vec3::splat(0.5)).floor().as_ivec3()).clamp(glam::IVec3::ZERO, max);
        let mut m = 0.0f32;
        for z in a.z..=b.z {
            for y in a.y..=b.y {
                for x in a.x..=b.x {
                    let v = self.voxel(x as u32, y as u32, z as u32);
                    m = m.max(v[0]).max(v[1]).max(v[2]);
                }
            }
        }
        m
    }
}

/// A spatially varying quantity of a heterogeneous medium.
#[derive(Clone, Debug, PartialEq)]
pub enum Volume {
    /// The same spectrum everywhere (Mitsuba's `constvolume`).
    Constant(Spectrum),
    /// Voxel data (Mitsuba's `gridvolume`): one channel is a plain number, three channels an
    /// RGB colour per voxel, upsampled as [`VolumeGrid::spectrum_local`] describes.
    Grid(Arc<VolumeGrid>),
}

impl Volume {
    #[inline]
    fn eval(&self, p: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Volume::Constant(s) => s.sample(wl),
            Volume::Grid(g) => g.spectrum_local(g.to_world.inv.transform_point3(p), wl),
        }
    }
}

/// Mitsuba's `heterogeneous` medium: σt(p) = `scale`·`sigma_t`(p), σs = σt·`albedo`(p), inside
/// the box of the `sigma_t` grid (empty outside it).
#[derive(Clone, Debug)]
pub struct GridMedium {
    sigma_t: Volume,
    albedo: Volume,
    scale: f32,
    /// The phase function.
    pub phase: PhaseFunction,
    /// Per-cell upper bounds of `sigma_t` (before `scale`) over the unit cube.
    majorants: Vec<f32>,
    majorant_res: UVec3,
    /// Mitsuba's `sample_emitters`: whether volpath samples lights at collisions here.
    pub sample_emitters: bool,
}

/// Cells per side of the majorant grid (at most; fewer for small grids).
const MAJORANT_RES: u32 = 16;

impl GridMedium {
    /// A heterogeneous medium. The extinction volume decides the medium's extent: a grid's unit
    /// cube, or all space for a constant.
    pub fn new(sigma_t: Volume, albedo: Volume, scale: f32, phase: PhaseFunction) -> Self {
        let (majorants, majorant_res) = match &sigma_t {
            Volume::Constant(_) => (vec![1.0], UVec3::ONE),
            Volume::Grid(g) => {
                let mr = g.res.min(UVec3::splat(MAJORANT_RES)).max(UVec3::ONE);
                let mut m = Vec::with_capacity((mr.x * mr.y * mr.z) as usize);
                let unbounded = if g.channels == 3 { 2.0 } else { 1.0 };
                for z in 0..mr.z {
                    for y in 0..mr.y {
                        for x in 0..mr.x {
                            let lo = UVec3::new(x, y, z).as_vec3() / mr.as_vec3();
                            let hi = (UVec3::new(x, y, z) + UVec3::ONE).as_vec3() / mr.as_vec3();
                            m.push(g.max_in(lo, hi) * unbounded);
                        }
                    }
                }
                (m, mr)
            }
        };
        Self {
            sigma_t,
            albedo,
            scale,
            phase,
            majorants,
            majorant_res,
            sample_emitters: true,
        }
    }

    /// (σa, σs) at a world-space point.
    #[inline]
    pub fn coefficients_at(
        &self,
        p: Vec3,
        wl: &SampledWavelengths,
    ) -> (SampledSpectrum, SampledSpectrum) {
        let st = self.sigma_t.eval(p, wl) * self.scale;
        let a = self.albedo.eval(p, wl);
        let ss = st * a;
        (st - ss, ss)
    }

    /// Calls `f` with the segments of the (unit-direction) `ray` over [0, ray.t_max] that have
    /// a constant majorant, in order, until `f` returns false.
    pub(crate) fn for_each_segment(
        &self,
        ray: &Ray,
        wl: &SampledWavelengths,
        mut f: impl FnMut(MajorantSegment) -> bool,
    ) {
        let g = match &self.sigma_t {
            Volume::Constant(s) => {
                f(MajorantSegment {
                    t_min: 0.0,
                    t_max: ray.t_max,
                    sigma_maj: s.sample(wl) * self.scale,
                });
                return;
            }
            Volume::Grid(g) => g,
        };
        // The ray in the unit cube; affine maps keep the ray parameter.
        let o = g.to_world.inv.transform_point3(ray.o);
        let d = g.to_world.inv.transform_vector3(ray.d);
        let inv_d = d.recip();
        let t0 = (Vec3::ZERO - o) * inv_d;
        let t1 = (Vec3::ONE - o) * inv_d;
        let t_enter = t0.min(t1).max_element().max(0.0);
        let t_exit = t0.max(t1).min_element().min(ray.t_max);
        if !(t_enter < t_exit) {
            return;
        }
        let res = self.majorant_res;
        let rf = res.as_vec3();
        let p = (o + d * t_enter) * rf;
        let mut cell = p
            .floor()
            .as_ivec3()
            .clamp(glam::IVec3::ZERO, res.as_ivec3() - 1);
        let mut t_next = [0.0f32; 3];
        let mut delta = [0.0f32; 3];
        let mut step = [0i32; 3];
        let mut stop = [0i32; 3];
        for a in 0..3 {
            if d[a] == 0.0 {
                t_next[a] = f32::INFINITY;
                delta[a] = f32::INFINITY;
                step[a] = 0;
                stop[a] = -2;
            } else if d[a] > 0.0 {
                let next = (cell[a] + 1) as f32 / rf[a];
                t_next[a] = t_enter + (next - (o[a] + d[a] * t_enter)) / d[a];
                delta[a] = 1.0 / (rf[a] * d[a]);
                step[a] = 1;
                stop[a] = res[a] as i32;
            } else {
                let next = cell[a] as f32 / rf[a];
                t_next[a] = t_enter + (next - (o[a] + d[a] * t_enter)) / d[a];
                delta[a] = -1.0 / (rf[a] * d[a]);
                step[a] = -1;
                stop[a] = -1;
            }
        }
        let mut t = t_enter;
        loop {
            let a = if t_next[0] < t_next[1] {
                if t_next[0] < t_next[2] {
                    0
                } else {
                    2
                }
            } else if t_next[1] < t_next[2] {
                1
            } else {
                2
            };
            let idx = ((cell.z as u32 * res.y + cell.y as u32) * res.x + cell.x as u32) as usize;
            let end = t_next[a].min(t_exit);
            if end > t {
                let seg = MajorantSegment {
                    t_min: t,
                    t_max: end,
                    sigma_maj: SampledSpectrum::splat(self.majorants[idx] * self.scale),
                };
                if !f(seg) {
                    return;
                }
            }
            if end >= t_exit {
                return;
            }
            t = end;
            cell[a] += step[a];
            if cell[a] == stop[a] {
                return;
            }
            t_next[a] += delta[a];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::SampledWavelengths;

    fn ramp_grid() -> VolumeGrid {
        // Density rising along x: voxel x has value x.
        let res = UVec3::new(8, 4, 4);
        let mut data = Vec::new();
        for _z in 0..4 {
            for _y in 0..4 {
                for x in 0..8 {
                    data.push(x as f32);
                }
            }
        }
        VolumeGrid::new(res, 1, data, Transform::default(), false).unwrap()
    }

    #[test]
    fn trilinear_lookup_interpolates_between_voxel_centres() {
        let g = ramp_grid();
        // Centre of voxel 2 is at (2.5)/8, of voxel 3 at 3.5/8.
        let v = g.lookup_local(Vec3::new(3.0 / 8.0, 0.5, 0.5))[0];
        assert!((v - 2.5).abs() < 1e-5, "{v}");
        // Clamped at the edge.
        assert_eq!(g.lookup_local(Vec3::new(0.01, 0.5, 0.5))[0], 0.0);
        assert_eq!(g.lookup_local(Vec3::new(1.5, 0.5, 0.5))[0], 0.0);
    }

    #[test]
    fn majorants_bound_the_density_along_rays() {
        let g = Arc::new(ramp_grid());
        let m = GridMedium::new(
            Volume::Grid(g.clone()),
            Volume::Constant(Spectrum::Constant(1.0)),
            2.0,
            PhaseFunction::Isotropic,
        );
        let wl = SampledWavelengths::sample_visible(0.3);
        let mut rng = crate::sampler::Pcg32::new(3, 1);
        for _ in 0..200 {
            let o = Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 3.0 - 1.0;
            let d = (Vec3::new(rng.uniform(), rng.uniform(), rng.uniform()) - 0.5).normalize();
            let ray = Ray { o, d, t_max: 10.0 };
            let mut last = 0.0;
            m.for_each_segment(&ray, &wl, |seg| {
                assert!(seg.t_min >= last - 1e-5 && seg.t_max >= seg.t_min);
                last = seg.t_max;
                for k in 0..=8 {
                    let t = seg.t_min + (seg.t_max - seg.t_min) * k as f32 / 8.0;
                    let (sa, ss) = m.coefficients_at(ray.at(t), &wl);
                    let st = (sa + ss).0[0];
                    assert!(
                        st <= seg.sigma_maj.0[0] * (1.0 + 1e-4) + 1e-5,
                        "{st} > {:?}",
                        seg
                    );
                }
                true
            });
        }
    }

    #[test]
    fn bad_grids_are_refused() {
        let t = Transform::default();
        assert!(matches!(
            VolumeGrid::new(UVec3::new(2, 1, 1), 1, vec![1.0], t, false),
            Err(GridError::WrongLength { .. })
        ));
        assert!(matches!(
            VolumeGrid::new(UVec3::new(1, 1, 1), 1, vec![-1.0], t, false),
            Err(GridError::BadValue { .. })
        ));
        assert!(matches!(
            VolumeGrid::new(UVec3::new(1, 1, 1), 2, vec![1.0, 1.0], t, false),
            Err(GridError::Channels(2))
        ));
    }

    /// An RGB grid whose two voxels have different maxima, against pip Mitsuba 3.9.1
    /// (scalar_spectral): `mi.load_dict({'type': 'gridvolume', 'grid':
    /// mi.VolumeGrid(data)})` with data[0, 0] = [[0.9, 0.1, 0.05], [0.05, 0.1, 0.3]], `eval`
    /// at p = (x, 0.5, 0.5) with wavelengths 450, 550, 650, 700 nm. Upsampling the
    /// interpolated RGB instead would give 0.165, 0.123, 0.737, 0.952 at x = 0.5.
    #[test]
    fn rgb_grid_spectra_match_mitsuba() {
        let g = VolumeGrid::new(
            UVec3::new(2, 1, 1),
            3,
            vec![0.9, 0.1, 0.05, 0.05, 0.1, 0.3],
            Transform::default(),
            false,
        )
        .unwrap();
        let wl = SampledWavelengths {
            lambda: [450.0, 550.0, 650.0, 700.0],
            pdf: [1.0; 4],
        };
        for (x, mitsuba) in [
            (0.5, [0.308071, 0.144114, 0.539764, 0.628702]),
            (0.375, [0.220575, 0.147135, 0.9425, 1.1169]),
            (0.25, [0.067275, 0.136953, 1.45235, 1.7375]),
            (0.75, [0.285646, 0.0984626, 0.0556455, 0.0495346]),
        ] {
            let s = g.spectrum_local(Vec3::new(x, 0.5, 0.5), &wl).0;
            for (a, b) in s.iter().zip(mitsuba) {
                // The sigmoid tables are fitted separately (turbid's own optimiser), so allow 0.2 %.
                assert!(
                    (a - b).abs() <= 2e-3 * b,
                    "x = {x}: {s:?} vs Mitsuba {mitsuba:?}"
                );
            }
        }
        // Nearest filtering: the voxel's own spectrum times its scale.
        let n = VolumeGrid::new(
            UVec3::new(2, 1, 1),
            3,
            vec![0.9, 0.1, 0.05, 0.05, 0.1, 0.3],
            Transform::default(),
            true,
        )
        .unwrap();
        let s = n.spectrum_local(Vec3::new(0.3, 0.5, 0.5), &wl).0;
        let v = g.spectrum_local(Vec3::new(0.25, 0.5, 0.5), &wl).0;
        for (a, b) in s.iter().zip(v) {
            assert!((a - b).abs() <= 1e-6 * b, "{s:?} vs {v:?}");
        }
    }
}
