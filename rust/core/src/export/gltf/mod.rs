//! Binary glTF 2.0 (`.glb`) export of a solved scene: the animated arm of both sequences, the
//! curve, the samples and the two surfaces, in one file that three.js, Blender,
//! `<model-viewer>` and any engine open. One writer, [`write()`], serves `velocurve gltf` and the
//! page's "Export glTF" (`Bundle.gltf` in the wasm layer, through [`to_bytes`]).
//!
//! # What is in the file
//! ```text
//! scene "velocurve"                          extras.velocurve = {format, axes, fps, frames,
//! │                                                              method, scene, arm}
//! ├─ curve               mesh: one LINE_STRIP per traced component (a closed one repeats its
//! │                      first point)
//! ├─ samples_velocity    mesh: POINTS, the velocity samples p₀ … p_N
//! ├─ samples_linear      mesh: POINTS, the linear samples
//! ├─ surface_g           mesh: triangles with normals, semi-transparent (BLEND), double-sided
//! ├─ surface_q           (both left out with `surfaces: false`, and when a mesh is empty)
//! ├─ arm_velocity        group: the arm driven by the animation "velocity"
//! │  └─ shoulder         T = base, R animated       ─┐ each of these also has a child
//! │     └─ elbow         T = L₀·r, R animated        │ `<joint>_bone` carrying the bone
//! │        └─ wrist      T = L₁·r, R animated        │ mesh (an octahedron from the joint
//! │           └─ hand    T = L₂·r (the hand tip)    ─┘ to the next, scaled by the length)
//! └─ arm_linear          the same, driven by the animation "linear"
//! animations "velocity", "linear": per joint one rotation channel, LINEAR, keyframes at
//!                                   tₙ = n/fps, the pose of sample n
//! ```
//! r is the arm's rest direction (`rest_dir`), so the node translations are the BVH offsets
//! ([`crate::ik::ArmConfig::rest_offsets`]) and the node rotations are
//! [`crate::ik::ArmPose::rotations`], the local
//! rotations relative to the rest pose in the BVH hierarchy: node world transforms compose to
//! [`crate::ik::fk`], hence at every tₙ the world position of `hand` is the arm's tip, which is
//! the sample pₙ wherever the arm reaches it (`reached`). The shoulder never moves (the base is
//! fixed), so no translation is animated. Each node's own rotation is the first keyframe, so a
//! viewer that plays one animation shows the other arm holding the start pose (both sequences
//! start at the same point). Rotations are unit quaternions, signs chosen so that consecutive
//! keyframes are less than 180° apart on the 4-sphere (slerp then takes the short way).
//!
//! # A node hierarchy, not a skin
//! The arm is rigid: every vertex of a bone belongs to one joint, so skin weights would add
//! JOINTS_0/WEIGHTS_0 attributes and inverse bind matrices without changing what is drawn.
//! A node hierarchy carries exactly the BVH's joints and every reader animates it; Blender imports
//! it as parented objects (the `hand` empty can be followed frame by frame, which the check
//! script does).
//!
//! # Axes and units
//! glTF is y-up with metres; scenes are z-up in scene units, taken as metres. Every position,
//! normal, offset and rotation is mapped by [`Up::Y`]: (x, y, z) ↦ (x, z, −y), a rotation by
//! −90° about x (lengths, angles and handedness kept; q ↦ r·q·r⁻¹ for rotations). So in the file
//! a scene point p is at (p.x, p.z, −p.y). Blender's importer turns y-up back to z-up, so in
//! Blender the coordinates are the scene's own again.
//!
//! # Size: quantised surfaces
//! The surfaces are most of the file. With `f32` positions and normals the paper's arm preset
//! (`arm-24fps.json`, meshes at its resolution 48: 7216 vertices, 14208 triangles) took 273 KB;
//! with positions as normalised `i16` and normals as normalised `i8` (the `KHR_mesh_quantization`
//! extension, listed in `extensionsRequired`; read by three.js, Blender ≥ 3.x, Babylon.js,
//! `<model-viewer>`) it takes 187 KB. The quantisation step is h/32767 (h the mesh's largest
//! half extent; 1.5e-5 m there), normals are within 0.39°. Everything else stays `f32`.
//! Without surfaces (`surfaces: false`) the file uses no extension.
//!
//! # Document model
//! The JSON is written as text, object by object (`doc::Obj`), and so is the GLB container (a
//! 12-byte header and two chunks, `doc.rs`). Measured in the page's wasm (gzip -9 of the release
//! build, 142,684 bytes before the export): with the `gltf-json` crate (the `gltf` crate's typed
//! schema, serde-serialised) it grew to 174,605 bytes (+31.9 KB, +22%), far over the README's
//! 150 KiB budget, for a document of a few dozen objects; building `serde_json::Value`s with
//! `json!` gave 160,068 (every key an allocation and a map insertion, inlined); written as text,
//! 155,961 (+13.3 KB). What a typed model would guarantee is checked instead: the Khronos
//! glTF-Validator reports 0 errors and 0 warnings on every preset (`tests/e2e/gltf.test.mjs`),
//! and the `gltf` crate reads the file back in the tests (`tests.rs`).
//!
//! Colours are the page's (`web/src/objects.js`), converted from sRGB to glTF's linear base
//! colour factors. Indices are `u16` when the mesh has fewer than 65535 vertices.

mod doc;
#[cfg(test)]
mod tests;

use super::{ExportError, Up};
use crate::mesh::{Mesh, Mesher};
use crate::solve::{Sequence, Solution, Which};
use crate::Error;
use doc::{array, push, Doc, Obj, ARRAY_BUFFER};
use glam::{DQuat, DVec3};
use std::io::Write;

/// The extension that allows the surfaces' `i16` positions and `i8` normals.
const QUANTIZATION: &str = "KHR_mesh_quantization";

/// glTF primitive modes.
const POINTS: u32 = 0;
const LINE_STRIP: u32 = 3;
const TRIANGLES: u32 = 4;

/// Names of the arm's nodes, root first: the joints of the BVH hierarchy, then the hand tip.
pub const JOINT_NAMES: [&str; 4] = ["shoulder", "elbow", "wrist", "hand"];

/// Colours of the page (`web/src/objects.js`), sRGB.
const VELOCITY: u32 = 0xffb74d;
const LINEAR: u32 = 0x4fc3f7;

/// What goes into the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GltfOptions {
    /// Both surfaces as triangle meshes (at the scene's `resolution`): the bulk of the file.
    pub surfaces: bool,
}

impl Default for GltfOptions {
    fn default() -> Self {
        GltfOptions { surfaces: true }
    }
}

/// The scene `sol` as a binary glTF 2.0 file (see the module docs) to `out`; meshes the surfaces
/// with `mesher` when `options.surfaces`. Fails when a surface does not mesh or the file would
/// pass GLB's 4 GiB ([`ExportError::Scene`]), or when `out` fails ([`ExportError::Io`]).
pub fn write(
    sol: &Solution,
    options: &GltfOptions,
    mesher: &mut Mesher,
    out: &mut impl Write,
) -> Result<(), ExportError> {
    let meshes = match options.surfaces {
        true => Some([sol.mesh(mesher, Which::G)?, sol.mesh(mesher, Which::Q)?]),
        false => None,
    };
    write_meshes(sol, meshes.as_ref(), out)
}

/// [`write()`] into a byte vector (`Bundle.gltf` in the wasm layer).
pub fn to_bytes(sol: &Solution, options: &GltfOptions, mesher: &mut Mesher) -> Result<Vec<u8>, Error> {
    let mut out = Vec::new();
    write(sol, options, mesher, &mut out).map_err(|e| match e {
        ExportError::Scene(e) => e,
        // Writing into a Vec cannot fail.
        ExportError::Io(e) => Error::new(format!("glTF: {e}")),
    })?;
    Ok(out)
}

/// The glTF file of `sol` to `out`, with `surfaces` (g, q) as meshes when given (the meshes
/// [`write()`] makes, or ones the caller kept).
pub fn write_meshes(
    sol: &Solution,
    surfaces: Option<&[Mesh; 2]>,
    out: &mut impl Write,
) -> Result<(), ExportError> {
    let up = Up::Y;
    let mut d = Doc::default();
    let mut top: Vec<String> = Vec::new();

    let curve_mat = material(&mut d, "curve", 0xffffff, 1.0);
    let mut prims = Vec::new();
    for c in sol.components.iter().filter(|c| c.points.len() >= 2) {
        let first = c.closed.then_some(c.points[0]);
        let pos = d.floats(
            &flat(c.points.iter().copied().chain(first).map(|p| up.point(p))),
            3,
            Some(ARRAY_BUFFER),
            true,
        );
        prims.push(primitive(pos, None, None, curve_mat, LINE_STRIP));
    }
    if !prims.is_empty() {
        top.push(mesh_node(&mut d, "curve", &prims, Obj::new()).to_string());
    }

    for (seq, color) in [(Sequence::Velocity, VELOCITY), (Sequence::Linear, LINEAR)] {
        let name = format!("samples_{}", seq.name());
        let pts = flat(sol.samples(seq).iter().map(|s| up.point(s.p)));
        if !pts.is_empty() {
            let mat = material(&mut d, &name, color, 1.0);
            let pos = d.floats(&pts, 3, Some(ARRAY_BUFFER), true);
            top.push(
                mesh_node(&mut d, &name, &[primitive(pos, None, None, mat, POINTS)], Obj::new()).to_string(),
            );
        }
    }

    let mut quantized = false;
    for (m, name, color) in
        surfaces.iter().flat_map(|[g, q]| [(g, "surface_g", 0x5c6bc0), (q, "surface_q", 0x26a69a)])
    {
        if m.indices.is_empty() {
            continue;
        }
        let mat = material(&mut d, name, color, 0.35);
        let (pos, c, h) = d.positions_i16(&map_f32(&m.positions, false));
        let nrm = d.normals_i8(&map_f32(&m.normals, true));
        let idx = d.indices(&m.indices, m.positions.len() / 3);
        let prim = primitive(pos, Some(nrm), Some(idx), mat, TRIANGLES);
        // The node dequantises the positions (see `Doc::positions_i16`).
        let transform = Obj::new().floats("translation", &c).floats("scale", &[h, h, h]);
        top.push(mesh_node(&mut d, name, &[prim], transform).to_string());
        quantized = true;
    }

    let frames = sol.samples(Sequence::Velocity).len();
    let times: Vec<f32> = (0..frames).map(|n| (n as f64 / sol.scene.fps) as f32).collect();
    let input = (!times.is_empty()).then(|| d.floats(&times, 1, None, true));
    let bone = bone_geometry(&mut d);
    for (seq, color) in [(Sequence::Velocity, VELOCITY), (Sequence::Linear, LINEAR)] {
        let name = format!("arm_{}", seq.name());
        let mat = material(&mut d, &name, color, 1.0);
        let prim = primitive(bone[0], Some(bone[1]), None, mat, TRIANGLES);
        let mesh = push(
            &mut d.meshes,
            Obj::new().str("name", &format!("{name}_bone")).raw("primitives", &array(&[prim])).done(),
        );
        top.push(arm(&mut d, sol, seq, input, mesh).to_string());
    }

    // The scene file (normalised) and what is needed to relate the file to it.
    let info = Obj::new()
        .num("format", 1)
        .str("axes", "y-up: glTF (x, y, z) = scene (x, z, -y); scene units as metres")
        .num("fps", sol.scene.fps)
        .num("frames", frames)
        .str("method", sol.sampling.method.name())
        .raw("scene", &sol.scene.to_json().to_string())
        .raw("arm", &sol.arm.config.to_json().to_string());
    let extras = Obj::new().raw("velocurve", &info.done()).done();
    let scene = Obj::new().str("name", "velocurve").raw("nodes", &array(&top)).raw("extras", &extras);
    let asset =
        Obj::new().str("version", "2.0").str("generator", concat!("velocurve ", env!("CARGO_PKG_VERSION")));
    let mut root = Obj::new().raw("asset", &asset.done());
    if quantized {
        let ext = format!("[\"{QUANTIZATION}\"]");
        root = root.raw("extensionsUsed", &ext).raw("extensionsRequired", &ext);
    }
    d.glb(root.num("scene", 0).raw("scenes", &array(&[scene.done()])), out)
}

/// x y z triples of `points`, as `f32`.
fn flat(points: impl Iterator<Item = DVec3>) -> Vec<f32> {
    points.flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect()
}

/// Packed `f32` triples mapped to y-up ((x, y, z) ↦ (x, z, −y): exact in `f32`). Normals
/// (`unit`) that are not unit length — a vertex where the gradient vanished — become the scene's
/// +z, so that every normal in the file is a unit vector as glTF requires.
fn map_f32(v: &[f32], unit: bool) -> Vec<f32> {
    v.chunks_exact(3)
        .flat_map(|c| {
            let len2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            if unit && !((len2 - 1.0).abs() < 1e-4) {
                [0.0, 1.0, 0.0]
            } else {
                [c[0], c[2], -c[1]]
            }
        })
        .collect()
}

fn primitive(
    pos: usize,
    normals: Option<usize>,
    indices: Option<usize>,
    material: usize,
    mode: u32,
) -> String {
    let mut attributes = Obj::new().num("POSITION", pos);
    if let Some(n) = normals {
        attributes = attributes.num("NORMAL", n);
    }
    let mut p = Obj::new().raw("attributes", &attributes.done()).num("material", material).num("mode", mode);
    if let Some(i) = indices {
        p = p.num("indices", i);
    }
    p.done()
}

/// A mesh of `primitives` and the node carrying it (with the members in `node`); the node's index.
fn mesh_node(d: &mut Doc, name: &str, primitives: &[String], node: Obj) -> usize {
    let mesh = push(&mut d.meshes, Obj::new().str("name", name).raw("primitives", &array(primitives)).done());
    push(&mut d.nodes, node.str("name", name).num("mesh", mesh).done())
}

/// A glTF base colour factor (linear) from an sRGB hex colour.
fn linear_rgb(hex: u32) -> [f32; 3] {
    [16, 8, 0].map(|s| {
        let c = ((hex >> s) & 0xff) as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c as f64 + 0.055) / 1.055).powf(2.4) as f32
        }
    })
}

/// An opaque material, or a double-sided blended one when `alpha` < 1.
fn material(d: &mut Doc, name: &str, hex: u32, alpha: f32) -> usize {
    let [r, g, b] = linear_rgb(hex);
    let pbr = Obj::new()
        .floats("baseColorFactor", &[r, g, b, alpha])
        .num("metallicFactor", 0)
        .num("roughnessFactor", 0.8);
    let mut m = Obj::new().str("name", name).raw("pbrMetallicRoughness", &pbr.done());
    if alpha < 1.0 {
        m = m.str("alphaMode", "BLEND").raw("doubleSided", "true");
    }
    push(&mut d.materials, m.done())
}

/// An octahedral bone from (0, 0, 0) to (0, 1, 0), widest (0.08) at y = 0.1, with flat normals
/// (24 vertices, no indices): the shape Blender draws for bones. Returns the position and
/// normal accessors.
fn bone_geometry(d: &mut Doc) -> [usize; 2] {
    let (head, tail, w) = (DVec3::ZERO, DVec3::Y, 0.08);
    let ring = [
        DVec3::new(w, 0.1, 0.0),
        DVec3::new(0.0, 0.1, -w),
        DVec3::new(-w, 0.1, 0.0),
        DVec3::new(0.0, 0.1, w),
    ];
    let (mut pos, mut nrm) = (Vec::new(), Vec::new());
    for i in 0..4 {
        let (a, b) = (ring[i], ring[(i + 1) % 4]);
        // Counter-clockwise seen from outside.
        for tri in [[head, a, b], [tail, b, a]] {
            let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
            pos.extend(tri);
            nrm.extend([n; 3]);
        }
    }
    [
        d.floats(&flat(pos.into_iter()), 3, Some(ARRAY_BUFFER), true),
        d.floats(&flat(nrm.into_iter()), 3, Some(ARRAY_BUFFER), false),
    ]
}

/// Unit quaternions with consecutive ones in the same hemisphere (q and −q are one rotation).
fn continuous(qs: impl Iterator<Item = DQuat>) -> Vec<DQuat> {
    let mut out: Vec<DQuat> = Vec::new();
    for q in qs {
        let q = q.normalize();
        let q = match out.last() {
            Some(prev) if prev.dot(q) < 0.0 => -q,
            _ => q,
        };
        out.push(q);
    }
    out
}

fn quat_f32(q: DQuat) -> [f32; 4] {
    let q = q.as_quat().normalize();
    [q.x, q.y, q.z, q.w]
}

/// One arm (group node `arm_<seq>`) with the bone mesh `bone`, and its animation `<seq>` on the
/// keyframe times `input`; the group's index.
fn arm(d: &mut Doc, sol: &Solution, seq: Sequence, input: Option<usize>, bone: usize) -> usize {
    let up = Up::Y;
    let cfg = &sol.arm.config;
    let poses = sol.poses(seq);
    let offsets = cfg.rest_offsets().map(|o| up.point(o));
    let tracks: Vec<Vec<DQuat>> =
        (0..3).map(|j| continuous(poses.iter().map(|p| up.rotation(p.rotations[j])))).collect();

    // Built from the hand up, so that each node knows its child.
    let hand = Obj::new().str("name", JOINT_NAMES[3]).floats("translation", &offsets[2].as_vec3().to_array());
    let mut child = push(&mut d.nodes, hand.done());
    let mut joints = [child; 3];
    for j in (0..3).rev() {
        // The bone mesh along the rest offset: +y turned onto it, scaled by the segment length.
        let len = cfg.lengths[j] as f32;
        let turn = DQuat::from_rotation_arc(DVec3::Y, offsets[j].normalize());
        let b = Obj::new().str("name", &format!("{}_bone", JOINT_NAMES[j])).num("mesh", bone);
        let b = b.floats("rotation", &quat_f32(turn)).floats("scale", &[len, len, len]);
        let bone_node = push(&mut d.nodes, b.done());
        let translation = if j == 0 { up.point(cfg.base) } else { offsets[j - 1] };
        let rotation = tracks[j].first().copied().unwrap_or(DQuat::IDENTITY);
        let n =
            Obj::new().str("name", JOINT_NAMES[j]).floats("translation", &translation.as_vec3().to_array());
        let n = n.floats("rotation", &quat_f32(rotation)).raw("children", &format!("[{child},{bone_node}]"));
        child = push(&mut d.nodes, n.done());
        joints[j] = child;
    }
    let group =
        Obj::new().str("name", &format!("arm_{}", seq.name())).raw("children", &format!("[{}]", joints[0]));
    let group = push(&mut d.nodes, group.done());

    if let Some(input) = input {
        let interpolation = if poses.len() >= 2 { "LINEAR" } else { "STEP" };
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        for (j, track) in tracks.iter().enumerate() {
            let data: Vec<f32> = track.iter().flat_map(|&q| quat_f32(q)).collect();
            let output = d.floats(&data, 4, None, false);
            let target = Obj::new().num("node", joints[j]).str("path", "rotation").done();
            channels.push(Obj::new().num("sampler", samplers.len()).raw("target", &target).done());
            samplers.push(
                Obj::new()
                    .num("input", input)
                    .str("interpolation", interpolation)
                    .num("output", output)
                    .done(),
            );
        }
        let anim = Obj::new()
            .str("name", seq.name())
            .raw("channels", &array(&channels))
            .raw("samplers", &array(&samplers));
        push(&mut d.animations, anim.done());
    }
    group
}
