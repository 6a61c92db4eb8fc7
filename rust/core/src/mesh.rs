//! Triangle meshes of an implicit surface f = 0 over an axis-aligned box, for display.
//!
//! The function is sampled on a regular grid of `resolution` cells per axis (one more sample
//! per axis) and meshed with Naive Surface Nets from the `fast-surface-nets` crate. Vertex
//! positions are mapped from grid to scene coordinates, and normals are the exact gradient
//! ∇f/|∇f| of the expression at each vertex rather than the grid's finite differences.
//! Output is packed to `f32` once, here, at the boundary to the renderer.

use crate::expr::{Batch, Jet1};
use crate::surface::Surface;
use crate::Error;
use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{surface_nets, SurfaceNetsBuffer};
use glam::DVec3;

/// Largest mesh resolution accepted (cells per axis).
pub const MAX_RESOLUTION: u32 = 256;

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

/// Reusable buffers so that re-meshing after a parameter change does not reallocate.
#[derive(Default)]
pub struct Mesher {
    field: Vec<f32>,
    buffer: SurfaceNetsBuffer,
    row: Vec<f64>,
    batch: Batch<f64>,
    points: Vec<[f64; 3]>,
    jets: Vec<Jet1>,
    jet_batch: Batch<Jet1>,
}

impl Mesher {
    /// Mesh `surface` over the box `bounds` with `resolution` cells per axis (2..=256).
    pub fn mesh(&mut self, surface: &Surface, bounds: [DVec3; 2], resolution: u32) -> Result<Mesh, Error> {
        if !(2..=MAX_RESOLUTION).contains(&resolution) {
            return Err(Error::at(
                "resolution",
                format!("must be an integer from 2 to {MAX_RESOLUTION}, got {resolution}"),
            ));
        }
        let n = resolution + 1;
        let shape = RuntimeShape::<u32, 3>::new([n, n, n]);
        let (lo, hi) = (bounds[0], bounds[1]);
        let step = (hi - lo) / resolution as f64;
        self.field.clear();
        self.field.resize(shape.usize(), 0.0);
        let expr = surface.expr();
        // Linearisation order of ndshape: x fastest, then y, then z. One grid row (x = 0..n at
        // fixed y, z) at a time: the row evaluator shares the tape's dispatch among the row's
        // points and computes what depends only on y and z once per row.
        self.row.resize(n as usize, 0.0);
        for (r, row_out) in self.field.chunks_exact_mut(n as usize).enumerate() {
            let (y, z) = ((r % n as usize) as f64, (r / n as usize) as f64);
            let py = lo.y + step.y * y;
            let pz = lo.z + step.z * z;
            expr.eval_row(lo.x, step.x, py, pz, &mut self.row, &mut self.batch);
            for (f, &v) in row_out.iter_mut().zip(&self.row) {
                // Non-finite values (outside the domain of sqrt, ln, …) count as "outside".
                *f = if v.is_finite() { (v as f32).clamp(-1e30, 1e30) } else { 1e30 };
            }
        }
        surface_nets(&self.field, &shape, [0; 3], [n - 1; 3], &mut self.buffer);
        // Exact normals: the gradient at every vertex, in batches.
        self.points.clear();
        self.points.extend(
            self.buffer
                .positions
                .iter()
                .map(|pg| (lo + step * DVec3::new(pg[0] as f64, pg[1] as f64, pg[2] as f64)).to_array()),
        );
        self.jets.resize(self.points.len(), Jet1::default());
        expr.eval_points(&self.points, &mut self.jets, &mut self.jet_batch);
        let mut mesh = Mesh {
            positions: Vec::with_capacity(self.points.len() * 3),
            normals: Vec::with_capacity(self.points.len() * 3),
            indices: self.buffer.indices.clone(),
        };
        for ((p, j), ng) in self.points.iter().zip(&self.jets).zip(&self.buffer.normals) {
            let g = DVec3::from_array(j.g);
            let nrm = if g.is_finite() && g.length_squared() > 0.0 {
                g.normalize()
            } else {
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

    #[test]
    fn resolution_is_checked() {
        let s = Surface::parse("z", &[]).unwrap();
        let b = [DVec3::splat(-1.0), DVec3::splat(1.0)];
        let e = Mesher::default().mesh(&s, b, 300).unwrap_err();
        assert_eq!(e.to_string(), "resolution: must be an integer from 2 to 256, got 300");
    }
}
