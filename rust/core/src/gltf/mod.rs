//! Binary glTF 2.0 (`.glb`) export of a solved scene: the animated arm of both sequences, the
//! curve, the samples and the two surfaces, in one file that three.js, Blender,
//! `<model-viewer>` and any engine open. One writer, [`Solution::gltf`], serves `velocurve gltf`
//! and the page's "Export glTF" (`Bundle.gltf` in the wasm layer).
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
//! ([`ArmConfig::rest_offsets`]) and the node rotations are [`ArmPose::rotations`], the local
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
//! # Document model
//! The `gltf-json` crate (the JSON schema types of the `gltf` crate, serde-serialised), with its
//! `names` and `extras` features; the GLB container (a 12-byte header and two chunks) is written
//! here ([`doc`]). Its cost in the page's wasm was measured (README, "Using the exports"). The
//! file is checked by the Khronos glTF-Validator (0 errors, 0 warnings on every preset:
//! `tests/e2e/gltf.test.mjs`) and read back by the `gltf` crate in the tests.
//!
//! Colours are the page's (`web/src/objects.js`), converted from sRGB to glTF's linear base
//! colour factors. Accessors are `f32` (indices `u16` when the mesh has fewer than 65535
//! vertices); nothing is quantised or compressed, so every reader opens the file without
//! extensions.

mod doc;
#[cfg(test)]
mod tests;

use crate::bvh::Up;
use crate::ik::ArmConfig;
use crate::mesh::{Mesh, Mesher};
use crate::solve::{Sequence, Solution, Which};
use crate::Error;
use doc::Doc;
use glam::{DQuat, DVec3};
use gltf_json as json;
use json::accessor::Type;
use json::animation::{Channel, Interpolation, Property, Sampler, Target as AnimTarget};
use json::buffer::Target;
use json::material::{AlphaMode, PbrBaseColorFactor, PbrMetallicRoughness, StrengthFactor};
use json::mesh::{Mode, Primitive, Semantic};
use json::validation::Checked::Valid;
use json::Index;
use serde_json::json;
use std::collections::BTreeMap;

/// The extension that allows the surfaces' `i16` positions and `i8` normals.
const QUANTIZATION: &str = "KHR_mesh_quantization";

/// Names of the arm's nodes, root first: the joints of the BVH hierarchy, then the hand tip.
pub const JOINT_NAMES: [&str; 4] = ["shoulder", "elbow", "wrist", "hand"];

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

impl Solution {
    /// The scene as a binary glTF 2.0 file (see the module docs); meshes the surfaces with
    /// `mesher` when `options.surfaces`.
    pub fn gltf(&self, mesher: &mut Mesher, options: &GltfOptions) -> Result<Vec<u8>, Error> {
        let meshes = match options.surfaces {
            true => Some([self.mesh(mesher, Which::G)?, self.mesh(mesher, Which::Q)?]),
            false => None,
        };
        write(self, meshes.as_ref())
    }
}

/// The glTF file of `sol`, with `surfaces` (g, q) as meshes when given.
pub fn write(sol: &Solution, surfaces: Option<&[Mesh; 2]>) -> Result<Vec<u8>, Error> {
    let up = Up::Y;
    let mut d = Doc::default();
    d.root.asset.generator = Some(format!("velocurve {}", env!("CARGO_PKG_VERSION")));
    let mut top = Vec::new();

    let curve_mat = material(&mut d, "curve", 0xffffff, 1.0);
    let prims: Vec<Primitive> = sol
        .components
        .iter()
        .filter(|c| c.points.len() >= 2)
        .map(|c| {
            let mut pts: Vec<DVec3> = c.points.clone();
            if c.closed {
                pts.push(c.points[0]);
            }
            let pos = d.floats(
                &flat(pts.iter().map(|&p| up.point(p))),
                Type::Vec3,
                Some(Target::ArrayBuffer),
                true,
            );
            primitive(pos, None, None, curve_mat, Mode::LineStrip)
        })
        .collect();
    if !prims.is_empty() {
        top.push(mesh_node(&mut d, "curve", prims));
    }

    for (seq, color) in [(Sequence::Velocity, 0xffb74d), (Sequence::Linear, 0x4fc3f7)] {
        let name = format!("samples_{}", seq.name());
        let mat = material(&mut d, &name, color, 1.0);
        let pts = flat(sol.samples(seq).iter().map(|s| up.point(s.p)));
        if !pts.is_empty() {
            let pos = d.floats(&pts, Type::Vec3, Some(Target::ArrayBuffer), true);
            top.push(mesh_node(&mut d, &name, vec![primitive(pos, None, None, mat, Mode::Points)]));
        }
    }

    let mut quantized = false;
    if let Some(meshes) = surfaces {
        for (m, name, color) in [(&meshes[0], "surface_g", 0x5c6bc0), (&meshes[1], "surface_q", 0x26a69a)] {
            if m.indices.is_empty() {
                continue;
            }
            let mat = material(&mut d, name, color, 0.35);
            let (pos, c, h) = d.positions_i16(&map_f32(&m.positions, false));
            let nrm = d.normals_i8(&map_f32(&m.normals, true));
            let idx = d.indices(&m.indices, m.positions.len() / 3);
            let node =
                mesh_node(&mut d, name, vec![primitive(pos, Some(nrm), Some(idx), mat, Mode::Triangles)]);
            let n = &mut d.root.nodes[node.value()];
            (n.translation, n.scale) = (Some(c), Some([h; 3]));
            top.push(node);
            quantized = true;
        }
    }

    let times: Vec<f32> =
        (0..sol.samples(Sequence::Velocity).len()).map(|n| (n as f64 / sol.scene.fps) as f32).collect();
    let input = (!times.is_empty()).then(|| d.floats(&times, Type::Scalar, None, true));
    let bone = bone_geometry(&mut d);
    for (seq, color) in [(Sequence::Velocity, 0xffb74d), (Sequence::Linear, 0x4fc3f7)] {
        let name = format!("arm_{}", seq.name());
        let mat = material(&mut d, &name, color, 1.0);
        let mesh = d.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(format!("{name}_bone")),
            primitives: vec![primitive(bone[0], Some(bone[1]), None, mat, Mode::Triangles)],
            weights: None,
        });
        top.push(arm(&mut d, sol, seq, input, mesh));
    }

    let extras = json!({"velocurve": {
        "format": 1,
        "axes": "y-up: glTF (x, y, z) = scene (x, z, -y); scene units as metres",
        "fps": sol.scene.fps,
        "frames": times.len(),
        "method": sol.sampling.method.name(),
        "scene": sol.scene.to_json(),
        "arm": sol.arm.config.to_json(),
    }});
    let extras = serde_json::value::to_raw_value(&extras)
        .map_err(|e| Error::new(format!("glTF: cannot write the extras: {e}")))?;
    let scene = d.root.push(json::Scene {
        extensions: None,
        extras: Some(extras),
        name: Some("velocurve".into()),
        nodes: top,
    });
    d.root.scene = Some(scene);
    if quantized {
        d.root.extensions_used.push(QUANTIZATION.into());
        d.root.extensions_required.push(QUANTIZATION.into());
    }
    d.glb()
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
    pos: Index<json::Accessor>,
    normals: Option<Index<json::Accessor>>,
    indices: Option<Index<json::Accessor>>,
    material: Index<json::Material>,
    mode: Mode,
) -> Primitive {
    let mut attributes = BTreeMap::from([(Valid(Semantic::Positions), pos)]);
    if let Some(n) = normals {
        attributes.insert(Valid(Semantic::Normals), n);
    }
    Primitive {
        attributes,
        extensions: None,
        extras: None,
        indices,
        material: Some(material),
        mode: Valid(mode),
        targets: None,
    }
}

fn mesh_node(d: &mut Doc, name: &str, primitives: Vec<Primitive>) -> Index<json::Node> {
    let mesh = d.root.push(json::Mesh {
        extensions: None,
        extras: None,
        name: Some(name.into()),
        primitives,
        weights: None,
    });
    d.root.push(json::Node { mesh: Some(mesh), name: Some(name.into()), ..Default::default() })
}

/// A glTF base colour factor (linear) from an sRGB hex colour.
fn linear_rgb(hex: u32) -> [f32; 3] {
    [16, 8, 0].map(|s| {
        let c = ((hex >> s) & 0xff) as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

fn material(d: &mut Doc, name: &str, hex: u32, alpha: f32) -> Index<json::Material> {
    let [r, g, b] = linear_rgb(hex);
    let blend = alpha < 1.0;
    d.root.push(json::Material {
        name: Some(name.into()),
        alpha_mode: Valid(if blend { AlphaMode::Blend } else { AlphaMode::Opaque }),
        double_sided: blend,
        pbr_metallic_roughness: PbrMetallicRoughness {
            base_color_factor: PbrBaseColorFactor([r, g, b, alpha]),
            metallic_factor: StrengthFactor(0.0),
            roughness_factor: StrengthFactor(0.8),
            ..Default::default()
        },
        ..Default::default()
    })
}

/// An octahedral bone from (0, 0, 0) to (0, 1, 0), widest (0.08) at y = 0.1, with flat normals
/// (24 vertices, no indices): the shape Blender draws for bones. Returns the position and
/// normal accessors.
fn bone_geometry(d: &mut Doc) -> [Index<json::Accessor>; 2] {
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
        d.floats(&flat(pos.into_iter()), Type::Vec3, Some(Target::ArrayBuffer), true),
        d.floats(&flat(nrm.into_iter()), Type::Vec3, Some(Target::ArrayBuffer), false),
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

/// One arm (group node `arm_<seq>`) and its animation `<seq>`.
fn arm(
    d: &mut Doc,
    sol: &Solution,
    seq: Sequence,
    input: Option<Index<json::Accessor>>,
    bone: Index<json::Mesh>,
) -> Index<json::Node> {
    let up = Up::Y;
    let cfg: &ArmConfig = &sol.arm.config;
    let poses = sol.poses(seq);
    let offsets = cfg.rest_offsets().map(|o| up.point(o));
    let tracks: Vec<Vec<DQuat>> =
        (0..3).map(|j| continuous(poses.iter().map(|p| up.rotation(p.rotations[j])))).collect();

    // Build from the hand up, so that each node knows its child.
    let mut child = d.root.push(json::Node {
        name: Some(JOINT_NAMES[3].into()),
        translation: Some(offsets[2].as_vec3().to_array()),
        ..Default::default()
    });
    let mut joints = [child; 3];
    for j in (0..3).rev() {
        // The bone mesh along the rest offset: +y turned onto it, scaled by the segment length.
        let len = cfg.lengths[j];
        let turn = DQuat::from_rotation_arc(DVec3::Y, offsets[j] / len);
        let bone_node = d.root.push(json::Node {
            name: Some(format!("{}_bone", JOINT_NAMES[j])),
            mesh: Some(bone),
            rotation: Some(json::scene::UnitQuaternion(quat_f32(turn))),
            scale: Some([len as f32; 3]),
            ..Default::default()
        });
        let translation = if j == 0 { up.point(cfg.base) } else { offsets[j - 1] };
        let rotation = tracks[j].first().copied().unwrap_or(DQuat::IDENTITY);
        child = d.root.push(json::Node {
            name: Some(JOINT_NAMES[j].into()),
            translation: Some(translation.as_vec3().to_array()),
            rotation: Some(json::scene::UnitQuaternion(quat_f32(rotation))),
            children: Some(vec![child, bone_node]),
            ..Default::default()
        });
        joints[j] = child;
    }
    let group = d.root.push(json::Node {
        name: Some(format!("arm_{}", seq.name())),
        children: Some(vec![joints[0]]),
        ..Default::default()
    });

    if let Some(input) = input {
        let interpolation = if poses.len() >= 2 { Interpolation::Linear } else { Interpolation::Step };
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        for (j, track) in tracks.iter().enumerate() {
            let data: Vec<f32> = track.iter().flat_map(|&q| quat_f32(q)).collect();
            let output = d.floats(&data, Type::Vec4, None, false);
            let sampler = Index::push(
                &mut samplers,
                Sampler {
                    extensions: None,
                    extras: None,
                    input,
                    interpolation: Valid(interpolation),
                    output,
                },
            );
            channels.push(Channel {
                sampler,
                target: AnimTarget {
                    extensions: None,
                    extras: None,
                    node: joints[j],
                    path: Valid(Property::Rotation),
                },
                extensions: None,
                extras: None,
            });
        }
        d.root.push(json::Animation {
            extensions: None,
            extras: None,
            channels,
            name: Some(seq.name().into()),
            samplers,
        });
    }
    group
}
