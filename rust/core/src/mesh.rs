//! Triangle meshes of an implicit surface f = 0 over an axis-aligned box, for display.
//!
//! The function is sampled on a regular grid of `resolution` cells per axis (one more sample
//! per axis) and meshed with Naive Surface Nets: one vertex per grid cell whose corners change
//! sign, at the mean of the edge crossings, and one quad per grid edge that changes sign. This
//! is the algorithm of the `fast-surface-nets` crate, and the output is the same, bit for bit
//! (a test compares them), but empty cells are skipped 64 at a time: the sign of every grid
//! row is kept as a bit mask, and the cells of a row of cells whose four corner rows agree are
//! never visited. Vertex positions are mapped from grid to scene coordinates, and normals are
//! the exact gradient ∇f/|∇f| of the expression at each vertex rather than the grid's finite
//! differences. Output is packed to `f32` once, here, at the boundary to the renderer.
//!
//! Why not call the crate: measured (callgrind instruction counts in `bench/README.md`), this
//! module meshes the benchmark torus 7–10× cheaper than `fast-surface-nets` with point-at-a-time
//! evaluation. The crate stays as a dev-dependency, the reference of the bit-for-bit test.
//!
//! The field is evaluated a grid row at a time ([`Expr::grid`]), and rows whose values provably
//! keep one sign (interval bounds, [`Grid::bounds`]) are not evaluated unless a neighbouring row
//! may differ. Cost: the field (~resolution³, less the rows skipped), then the vertices and the
//! normals (~surface area).
//!
//! [`Expr::grid`]: crate::expr::Expr::grid
//! [`Grid::bounds`]: crate::expr::Grid::bounds

use crate::expr::{Batch, Jet1};
use crate::surface::Surface;
use crate::Error;
use glam::DVec3;

/// Largest mesh resolution accepted (cells per axis).
pub const MAX_RESOLUTION: u32 = 256;

/// The one check of a mesh resolution (the scene's `resolution` and [`Mesher::mesh`]): an
/// integer from 2 to [`MAX_RESOLUTION`].
pub fn check_resolution(r: u64) -> Result<u32, Error> {
    if (2..=u64::from(MAX_RESOLUTION)).contains(&r) {
        Ok(r as u32)
    } else {
        Err(Error::at("resolution", format!("must be an integer from 2 to {MAX_RESOLUTION}, got {r}")))
    }
}

/// A triangle mesh with flat `f32` buffers, ready for a GPU.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// x, y, z per vertex.
    pub positions: Vec<f32>,
    /// Unit normal per vertex.
    pub normals: Vec<f32>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

/// Scratch buffers kept from one [`Mesher::mesh`] call to the next. They only grow: a call
/// allocates the three buffers of the returned [`Mesh`], and scratch only where the grid, the
/// compiled expression or the mesh is larger than in every earlier call.
#[derive(Default)]
pub struct Mesher {
    field: Vec<f32>,
    /// Per grid row (y, z), bit x set when field(x, y, z) < 0; `words` u64 per row.
    negative: Vec<u64>,
    /// Per grid row: NEGATIVE, POSITIVE (proven by bounds) or MIXED; and whether it is evaluated.
    classes: Vec<u8>,
    needed: Vec<bool>,
    nets: Nets,
    batch: Batch<f64>,
    points: Vec<[f64; 3]>,
    jets: Vec<Jet1>,
    jet_batch: Batch<Jet1>,
}

const MIXED: u8 = 0;
const NEGATIVE: u8 = 1;
const POSITIVE: u8 = 2;

/// The surface-nets buffers: vertices in grid coordinates, their cells, the triangles.
#[derive(Default)]
struct Nets {
    positions: Vec<[f32; 3]>,
    cells: Vec<[u32; 3]>,
    strides: Vec<u32>,
    /// Vertex index of a cell, by the stride of its minimal corner. Only the entries of the
    /// cells that have a vertex in the current mesh are meaningful; only those are read.
    stride_to_index: Vec<u32>,
    indices: Vec<u32>,
}

/// Corner i of a cell is at (i & 1, (i >> 1) & 1, (i >> 2) & 1); the 12 edges, as corner pairs,
/// in the order of `fast-surface-nets`.
const CUBE_EDGES: [[usize; 2]; 12] =
    [[0, 1], [0, 2], [0, 4], [1, 3], [1, 5], [2, 3], [2, 6], [3, 7], [4, 5], [4, 6], [5, 7], [6, 7]];

/// The corners as vectors.
const CORNERS: [[f32; 3]; 8] = {
    let mut c = [[0.0; 3]; 8];
    let mut i = 0;
    while i < 8 {
        c[i] = [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
        i += 1;
    }
    c
};

/// For each sign pattern of the 8 corners (bit i: corner i negative), the edges that change
/// sign (bit e: `CUBE_EDGES[e]`).
const CROSSINGS: [u16; 256] = {
    let mut t = [0u16; 256];
    let mut case = 0;
    while case < 256 {
        let mut e = 0;
        while e < 12 {
            let [a, b] = CUBE_EDGES[e];
            if (case >> a) & 1 != (case >> b) & 1 {
                t[case] |= 1 << e;
            }
            e += 1;
        }
        case += 1;
    }
    t
};

impl Nets {
    /// The 8 corner values of the cell whose minimal corner has stride `s`.
    #[inline]
    fn corners(field: &[f32], s: usize, n: usize) -> [f32; 8] {
        let nn = n * n;
        std::array::from_fn(|i| field[s + (i & 1) + n * ((i >> 1) & 1) + nn * ((i >> 2) & 1)])
    }

    /// The vertex of a cell with a sign change: (x, y, z) + the mean of the edge crossings,
    /// computed in `f32` in the order `fast-surface-nets` uses.
    #[inline]
    fn vertex(d: &[f32; 8], x: u32, y: u32, z: u32) -> [f32; 3] {
        let case = (0..8).fold(0, |m, i| m | (usize::from(d[i] < 0.0) << i));
        let mut edges = CROSSINGS[case];
        let count = edges.count_ones();
        let mut sum = [0f32; 3];
        while edges != 0 {
            let [c1, c2] = CUBE_EDGES[edges.trailing_zeros() as usize];
            edges &= edges - 1;
            let (d1, d2) = (d[c1], d[c2]);
            let t1 = d1 / (d1 - d2);
            let t2 = 1.0 - t1;
            let (a, b) = (CORNERS[c1], CORNERS[c2]);
            for k in 0..3 {
                sum[k] += t2 * a[k] + t1 * b[k];
            }
        }
        let c = sum.map(|v| v / count as f32);
        [x as f32 + c[0], y as f32 + c[1], z as f32 + c[2]]
    }

    /// The grid's estimate of the gradient at the vertex `s` (cell-local coordinates) of a cell:
    /// bilinear interpolation of the edge differences (`fast-surface-nets`' normal). Used only
    /// where the exact gradient is not finite.
    fn grid_gradient(d: &[f32; 8], s: [f32; 3]) -> [f32; 3] {
        let yzx = |v: [f32; 3]| [v[1], v[2], v[0]];
        let zxy = |v: [f32; 3]| [v[2], v[0], v[1]];
        let sub = |a: [f32; 3], b: [f32; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let mul = |a: [f32; 3], b: [f32; 3]| [a[0] * b[0], a[1] * b[1], a[2] * b[2]];
        let add = |a: [f32; 3], b: [f32; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        let d00 = sub([d[1], d[2], d[4]], [d[0]; 3]);
        let d10 = sub([d[5], d[3], d[6]], [d[4], d[1], d[2]]);
        let d01 = sub([d[3], d[6], d[5]], [d[2], d[4], d[1]]);
        let d11 = sub([d[7]; 3], [d[6], d[5], d[3]]);
        let neg = sub([1.0; 3], s);
        let a = mul(mul(yzx(neg), zxy(neg)), d00);
        let b = mul(mul(yzx(neg), zxy(s)), d10);
        let c = mul(mul(yzx(s), zxy(neg)), d01);
        let e = mul(mul(yzx(s), zxy(s)), d11);
        add(add(add(a, b), c), e)
    }

    /// Naive Surface Nets on `field` (n³ samples, x fastest), given the sign masks.
    fn run(&mut self, field: &[f32], negative: &[u64], n: usize) {
        let words = n.div_ceil(64);
        self.positions.clear();
        self.cells.clear();
        self.strides.clear();
        self.indices.clear();
        self.stride_to_index.resize(field.len(), u32::MAX);
        let cells_per_row = n - 1;
        for z in 0..n - 1 {
            for y in 0..n - 1 {
                let row = |yy: usize, zz: usize| &negative[(zz * n + yy) * words..][..words];
                let (a, b, c, d) = (row(y, z), row(y + 1, z), row(y, z + 1), row(y + 1, z + 1));
                for w in 0..words {
                    let all = a[w] & b[w] & c[w] & d[w];
                    let any = a[w] | b[w] | c[w] | d[w];
                    // Bit x of the next word's lowest bit, for the corner at x + 1.
                    let next = |v: &[u64]| if w + 1 < words { v[w + 1] << 63 } else { 0 };
                    let all1 = (all >> 1) | (next(a) & next(b) & next(c) & next(d));
                    let any1 = (any >> 1) | next(a) | next(b) | next(c) | next(d);
                    // Active: not all eight corners negative, and not all of them positive.
                    let mut active = !(all & all1) & (any | any1);
                    let first = w * 64;
                    if first + 64 > cells_per_row {
                        let keep = cells_per_row.saturating_sub(first);
                        active &= if keep >= 64 { u64::MAX } else { (1u64 << keep) - 1 };
                    }
                    while active != 0 {
                        let x = first + active.trailing_zeros() as usize;
                        active &= active - 1;
                        let s = (z * n + y) * n + x;
                        let dists = Self::corners(field, s, n);
                        self.stride_to_index[s] = self.positions.len() as u32;
                        self.positions.push(Self::vertex(&dists, x as u32, y as u32, z as u32));
                        self.cells.push([x as u32, y as u32, z as u32]);
                        self.strides.push(s as u32);
                    }
                }
            }
        }
        // Quads, exactly as `fast-surface-nets` makes them (no faces on the maximal planes).
        let Nets { positions, cells, strides, stride_to_index, indices } = self;
        let (sx, sy, sz) = (1, n, n * n);
        let last = n as u32 - 2;
        let mut quad = |p1: usize, p2: usize, b: usize, c: usize| {
            let negative_face = match (field[p1] < 0.0, field[p2] < 0.0) {
                (true, false) => false,
                (false, true) => true,
                _ => return,
            };
            let [v1, v2, v3, v4] = [p1, p1 - b, p1 - c, p1 - b - c].map(|s| stride_to_index[s]);
            let d2 = |i: u32, j: u32| {
                let (a, b) = (positions[i as usize], positions[j as usize]);
                let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
            };
            // Split the quad along its shorter diagonal.
            let q = if d2(v1, v4) < d2(v2, v3) {
                if negative_face {
                    [v1, v4, v2, v1, v3, v4]
                } else {
                    [v1, v2, v4, v1, v4, v3]
                }
            } else if negative_face {
                [v2, v3, v4, v2, v1, v3]
            } else {
                [v2, v4, v3, v2, v3, v1]
            };
            indices.extend_from_slice(&q);
        };
        for (&[x, y, z], &s) in cells.iter().zip(strides.iter()) {
            let s = s as usize;
            if y != 0 && z != 0 && x != last {
                quad(s, s + sx, sy, sz);
            }
            if x != 0 && z != 0 && y != last {
                quad(s, s + sy, sz, sx);
            }
            if x != 0 && y != 0 && z != last {
                quad(s, s + sz, sx, sy);
            }
        }
    }
}

impl Mesher {
    /// Mesh `surface` over the box `bounds` with `resolution` cells per axis (2..=256).
    pub fn mesh(&mut self, surface: &Surface, bounds: [DVec3; 2], resolution: u32) -> Result<Mesh, Error> {
        let resolution = check_resolution(u64::from(resolution))?;
        let n = resolution as usize + 1;
        let words = n.div_ceil(64);
        let (lo, hi) = (bounds[0], bounds[1]);
        let step = (hi - lo) / resolution as f64;
        self.field.resize(n * n * n, 0.0);
        self.negative.resize(n * n * words, 0); // every word is written below
        let expr = surface.expr();
        // x fastest, then y, then z, one grid row (x = 0..n at fixed y, z) at a time (see
        // `Expr::grid`). First the rows' bounds: a row whose values provably keep one sign is
        // only evaluated if a neighbouring row may differ (the cells between them may then
        // hold the surface); the others keep stale values, which are never read.
        let rows = n * n;
        let Mesher { field, negative, batch, classes, needed, .. } = self;
        let mut grid = expr.grid(lo.to_array(), step.to_array(), n, batch);
        classes.clear();
        classes.extend((0..rows).map(|r| match grid.bounds(r % n, r / n) {
            // Values in [lo, hi]: as f32 (clamped; -inf would count as outside) all < 0, or all ≥ 0.
            Some([lo, hi]) if lo > f64::NEG_INFINITY && (hi as f32) < 0.0 => NEGATIVE,
            Some([lo, _]) if lo >= 0.0 => POSITIVE,
            _ => MIXED,
        }));
        needed.clear();
        needed.resize(rows, false);
        for z in 0..n - 1 {
            for y in 0..n - 1 {
                let corners = [z * n + y, z * n + y + 1, (z + 1) * n + y, (z + 1) * n + y + 1];
                let c = classes[corners[0]];
                if c == MIXED || corners.iter().any(|&r| classes[r] != c) {
                    for r in corners {
                        needed[r] = true;
                    }
                }
            }
        }
        for r in 0..rows {
            let neg = &mut negative[r * words..(r + 1) * words];
            if !needed[r] {
                let all = classes[r] == NEGATIVE;
                for (w, word) in neg.iter_mut().enumerate() {
                    let bits = (n - 64 * w).min(64);
                    *word = if all { u64::MAX >> (64 - bits) } else { 0 };
                }
                continue;
            }
            let values = grid.values(r % n, r / n);
            let row = &mut field[r * n..(r + 1) * n];
            for (f, &v) in row.iter_mut().zip(values) {
                // Non-finite values (outside the domain of sqrt, ln, …) count as "outside".
                *f = if v.is_finite() { (v as f32).clamp(-1e30, 1e30) } else { 1e30 };
            }
            for (f32s, word) in row.chunks(64).zip(neg.iter_mut()) {
                *word = f32s.iter().rev().fold(0u64, |bits, &f| (bits << 1) | u64::from(f < 0.0));
            }
        }
        self.nets.run(&self.field, &self.negative, n);

        // Exact normals: the gradient at every vertex, in batches.
        let nets = &self.nets;
        self.points.clear();
        self.points.extend(
            nets.positions
                .iter()
                .map(|pg| (lo + step * DVec3::new(pg[0] as f64, pg[1] as f64, pg[2] as f64)).to_array()),
        );
        self.jets.resize(self.points.len(), Jet1::default());
        expr.eval_points(&self.points, &mut self.jets, &mut self.jet_batch);
        let mut mesh = Mesh {
            positions: Vec::with_capacity(self.points.len() * 3),
            normals: Vec::with_capacity(self.points.len() * 3),
            indices: nets.indices.clone(),
        };
        for (i, (p, j)) in self.points.iter().zip(&self.jets).enumerate() {
            let g = DVec3::from_array(j.g);
            let nrm = if g.is_finite() && g.length_squared() > 0.0 {
                g.normalize()
            } else {
                let d = Nets::corners(&self.field, nets.strides[i] as usize, n);
                let ng = Nets::grid_gradient(&d, Nets::vertex(&d, 0, 0, 0));
                DVec3::new(ng[0] as f64, ng[1] as f64, ng[2] as f64).normalize_or_zero()
            };
            mesh.positions.extend_from_slice(&[p[0] as f32, p[1] as f32, p[2] as f32]);
            mesh.normals.extend_from_slice(&[nrm.x as f32, nrm.y as f32, nrm.z as f32]);
        }
        Ok(mesh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_mesh_vertices_lie_near_the_sphere() {
        let s = Surface::parse("x^2 + y^2 + z^2 - 1", &[]).unwrap();
        let b = [DVec3::splat(-1.5), DVec3::splat(1.5)];
        let m = Mesher::default().mesh(&s, b, 32).unwrap();
        assert!(m.indices.len() > 1000 && m.indices.len() % 3 == 0);
        let cell = 3.0 / 32.0;
        for (v, nrm) in m.positions.chunks(3).zip(m.normals.chunks(3)) {
            let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() as f64;
            assert!((r - 1.0).abs() < cell, "vertex at radius {r}");
            // The normal is the radial direction.
            let d = (v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2]) as f64 / r;
            assert!(d > 0.999, "normal not radial: {d}");
        }
        let max_index = *m.indices.iter().max().unwrap() as usize;
        assert!(max_index < m.positions.len() / 3);
    }

    /// The same vertices (bit for bit) and triangles as the `fast-surface-nets` crate, on
    /// surfaces that touch the box faces, leave it, have NaN regions and flat zero regions.
    #[test]
    fn same_mesh_as_fast_surface_nets() {
        use fast_surface_nets::ndshape::{RuntimeShape, Shape};
        use fast_surface_nets::{surface_nets, SurfaceNetsBuffer};
        let cases = [
            ("(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.16", 64),
            ("z - 0.3*x - 0.1", 40),
            ("x^2 + y^2 + z^2 - 1", 70),
            ("sqrt(1 - x^2 - y^2) - z", 33),
            ("sin(3*x) * cos(2*y) + z", 129),
            ("x", 9),
            ("max(abs(x), abs(y)) - 0.5 + 0*z", 20),
        ];
        for (text, res) in cases {
            let s = Surface::parse(text, &[]).unwrap();
            let b = [DVec3::new(-1.5, -1.5, -0.75), DVec3::new(1.5, 1.5, 0.75)];
            let mut mesher = Mesher::default();
            let mine = mesher.mesh(&s, b, res).unwrap();
            // The crate on the whole field, every point evaluated.
            let n = res + 1;
            let shape = RuntimeShape::<u32, 3>::new([n, n, n]);
            let step = (b[1] - b[0]) / res as f64;
            let field: Vec<f32> = (0..shape.usize())
                .map(|i| {
                    let [x, y, z] = shape.delinearize(i as u32).map(|c| c as f64);
                    let v = s.value(b[0] + step * DVec3::new(x, y, z));
                    if v.is_finite() {
                        (v as f32).clamp(-1e30, 1e30)
                    } else {
                        1e30
                    }
                })
                .collect();
            let mut buf = SurfaceNetsBuffer::default();
            surface_nets(&field, &shape, [0; 3], [n - 1; 3], &mut buf);
            let skipped = mesher.needed.iter().filter(|&&x| !x).count();
            println!("{text}: {skipped} of {} rows skipped", mesher.needed.len());
            assert_eq!(mesher.nets.positions, buf.positions, "{text}: vertices");
            assert_eq!(mine.indices, buf.indices, "{text}: triangles");
            for (i, ng) in buf.normals.iter().enumerate() {
                let d = Nets::corners(&field, mesher.nets.strides[i] as usize, n as usize);
                assert_eq!(
                    Nets::grid_gradient(&d, Nets::vertex(&d, 0, 0, 0)),
                    *ng,
                    "{text}: grid normal {i}"
                );
            }
            assert!(!buf.indices.is_empty(), "{text}: empty");
        }
    }

    #[test]
    fn resolution_is_checked() {
        let s = Surface::parse("z", &[]).unwrap();
        let b = [DVec3::splat(-1.0), DVec3::splat(1.0)];
        let e = Mesher::default().mesh(&s, b, 300).unwrap_err();
        assert_eq!(e.to_string(), "resolution: must be an integer from 2 to 256, got 300");
    }
}
