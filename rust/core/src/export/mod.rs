//! The exports of a solved scene: one writer per format, each reading a [`Solution`] and
//! writing to any [`std::io::Write`] — the CLI's standard output or file, the wasm layer's
//! buffers.
//!
//! | format | writer | `velocurve` | wasm (`Bundle`) |
//! |---|---|---|---|
//! | JSON: samples, kinematics, arm angles, singular points, violations | [`json::write`] | `sample` | — |
//! | CSV: both sequences, a row per sample | [`csv::write`] | `sample --format csv` | `csv()` |
//! | BVH: the arm's motion ([`BvhOptions`]: sequence, [`Up`]) | [`bvh::write`] | `bvh` | `bvh`, `bvhWith` |
//! | binary glTF 2.0: arms, animations, curve, samples, surfaces ([`GltfOptions`]) | [`gltf::write`] | `gltf` | `gltf` (feature `gltf`) |
//!
//! The text formats are streamed: a writer writes as it reads the solution and keeps no text of
//! its own, so its memory is the solution's (glTF, whose container states its chunks' lengths
//! first, builds the file in memory). Their writers fail only when `out` does
//! ([`std::io::Result`]); the glTF writer also fails on the scene ([`ExportError::Scene`]: a
//! surface that does not mesh, a file over GLB's 4 GiB). Each module also has `to_string` (or
//! `to_bytes`), the same output collected in memory, for the wasm layer and the tests.
//!
//! Dependencies point one way: the writers read [`crate::solve`] and the types of its parts;
//! nothing in the solve knows a format. [`Up`] (which axis is up in a file, `axes.rs`) is shared
//! by BVH and glTF.

mod axes;
pub mod bvh;
pub mod csv;
pub mod gltf;
pub mod json;

pub use axes::Up;
pub use bvh::BvhOptions;
pub use gltf::GltfOptions;

#[cfg(doc)]
use crate::solve::Solution;
use crate::Error;
use std::fmt;

/// Why the glTF writer stopped.
#[derive(Debug)]
pub enum ExportError {
    /// The scene cannot be written in the format: a surface did not mesh, the file would pass
    /// a limit of the format. The CLI exits with code 2, as for bad input.
    Scene(Error),
    /// The output failed (a closed pipe, a full disk). The CLI exits with code 1.
    Io(std::io::Error),
}

impl From<Error> for ExportError {
    fn from(e: Error) -> Self {
        ExportError::Scene(e)
    }
}

impl From<std::io::Error> for ExportError {
    fn from(e: std::io::Error) -> Self {
        ExportError::Io(e)
    }
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::Scene(e) => e.fmt(f),
            ExportError::Io(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ExportError {}
