//! The export read back by another reader, the `gltf` crate (`gltf-reader` here), checked
//! against the solution: node names and hierarchy, keyframe times, hand positions by composing
//! the file's node transforms (not our FK), the surfaces dequantised against the meshes, and
//! the extras. The Khronos validator and three.js check the same files in
//! `tests/e2e/gltf.test.mjs`.

use super::*;
use crate::scene::Scene;
use glam::{Mat4, Quat, Vec3};
use gltf_reader::animation::util::ReadOutputs;
use gltf_reader::Gltf;

fn preset(name: &str) -> Solution {
    let path = format!("{}/../../tests/fixtures/presets/{name}.json", env!("CARGO_MANIFEST_DIR"));
    Scene::from_json_str(&std::fs::read_to_string(path).unwrap()).unwrap().solve().unwrap()
}

/// The scene's z-up point p in glTF's y-up axes, written out (not through `Up`).
fn y_up(p: DVec3) -> Vec3 {
    Vec3::new(p.x as f32, p.z as f32, -p.y as f32)
}

fn local(node: &gltf_reader::Node) -> Mat4 {
    let (t, r, s) = node.transform().decomposed();
    Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
}

/// The chain of nodes from the top-level node `name` down its first children.
fn chain<'a>(doc: &'a gltf_reader::Document, name: &str) -> Vec<gltf_reader::Node<'a>> {
    let scene = doc.default_scene().unwrap();
    let mut n = scene.nodes().find(|n| n.name() == Some(name)).unwrap_or_else(|| panic!("no node {name}"));
    let mut out = vec![n.clone()];
    while let Some(c) = n.children().next() {
        out.push(c.clone());
        n = c;
    }
    out
}

#[test]
fn reads_back_with_names_times_and_the_hand_on_every_sample() {
    let mut worst = 0.0f32;
    for name in ["arm-24fps", "viviani", "sphere-plane"] {
        let sol = preset(name);
        let bytes = to_bytes(&sol, &GltfOptions::default(), &mut Mesher::default()).unwrap();
        // The gltf crate does not know KHR_mesh_quantization (the surfaces), so skip its check of
        // extensionsRequired; everything read here is f32.
        let g = Gltf::from_slice_without_validation(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let doc = &g.document;
        assert_eq!(doc.extensions_required().collect::<Vec<_>>(), ["KHR_mesh_quantization"]);
        let anims: Vec<_> = doc.animations().collect();
        assert_eq!(anims.iter().map(|a| a.name().unwrap()).collect::<Vec<_>>(), ["velocity", "linear"]);
        for (anim, seq) in anims.iter().zip([Sequence::Velocity, Sequence::Linear]) {
            let nodes = chain(doc, &format!("arm_{}", seq.name()));
            let names: Vec<_> = nodes.iter().map(|n| n.name().unwrap()).collect();
            assert_eq!(
                names,
                ["arm_".to_string() + seq.name()]
                    .iter()
                    .map(String::as_str)
                    .chain(JOINT_NAMES)
                    .collect::<Vec<_>>()
            );
            let samples = sol.samples(seq);
            // Per node of the chain: its keyframed rotations (None: not animated).
            let mut rot: Vec<Option<Vec<Quat>>> = vec![None; nodes.len()];
            for ch in anim.channels() {
                let at =
                    nodes.iter().position(|n| n.index() == ch.target().node().index()).expect("a chain node");
                assert_eq!(ch.target().property(), gltf_reader::animation::Property::Rotation);
                assert_eq!(ch.sampler().interpolation(), gltf_reader::animation::Interpolation::Linear);
                let r = ch.reader(|_| Some(blob));
                let times: Vec<f32> = match r.read_inputs().unwrap() {
                    gltf_reader::accessor::Iter::Standard(it) => it.collect(),
                    _ => panic!("sparse times"),
                };
                assert_eq!(times.len(), samples.len());
                for (n, t) in times.iter().enumerate() {
                    let want = n as f64 / sol.scene.fps;
                    assert!((*t as f64 - want).abs() <= 1e-6 * want.max(1.0), "{name} t{n}: {t} vs {want}");
                }
                let Some(ReadOutputs::Rotations(q)) = r.read_outputs() else { panic!("not rotations") };
                let qs: Vec<Quat> = q.into_f32().map(Quat::from_array).collect();
                assert!(qs.iter().all(|q| (q.length() - 1.0).abs() < 1e-6));
                assert!(qs.windows(2).all(|w| w[0].dot(w[1]) >= 0.0), "{name}: keyframes on one hemisphere");
                rot[at] = Some(qs);
            }
            assert!(rot[0].is_none() && rot[4].is_none(), "only shoulder, elbow and wrist are animated");
            assert!(rot[1..4].iter().all(Option::is_some));
            for (n, s) in samples.iter().enumerate() {
                let mut world = Mat4::IDENTITY;
                for (i, node) in nodes.iter().enumerate() {
                    let mut m = local(node);
                    if let Some(qs) = &rot[i] {
                        let (sc, _, t) = m.to_scale_rotation_translation();
                        m = Mat4::from_scale_rotation_translation(sc, qs[n], t);
                    }
                    world *= m;
                }
                let hand = world.transform_point3(Vec3::ZERO);
                let err = hand.distance(y_up(sol.poses(seq)[n].tip));
                worst = worst.max(err);
                assert!(err < 1e-5, "{name} {} frame {n}: hand {hand} vs tip", seq.name());
                if sol.poses(seq)[n].reached {
                    assert!(hand.distance(y_up(s.p)) < 1e-5, "{name} frame {n}: hand {hand} vs sample");
                }
            }
        }
        let curve = doc.meshes().find(|m| m.name() == Some("curve")).unwrap();
        assert_eq!(curve.primitives().len(), sol.components.iter().filter(|c| c.points.len() >= 2).count());
        assert!(curve.primitives().all(|p| p.mode() == gltf_reader::mesh::Mode::LineStrip));
        let extras: serde_json::Value =
            serde_json::from_str(doc.default_scene().unwrap().extras().as_ref().unwrap().get()).unwrap();
        assert_eq!(extras["velocurve"]["scene"], sol.scene.to_json());
        assert_eq!(extras["velocurve"]["frames"], sol.samples(Sequence::Velocity).len());
    }
    eprintln!("glTF read back: max hand error {worst:e}");
}

/// A normalised integer vertex attribute of `g`, dequantised: x y z per vertex.
fn dequantise(acc: &gltf_reader::Accessor, blob: &[u8]) -> Vec<[f32; 3]> {
    let view = acc.view().unwrap();
    let stride = view.stride().unwrap();
    let at = view.offset() + acc.offset();
    (0..acc.count())
        .map(|i| {
            let b = &blob[at + i * stride..];
            std::array::from_fn(|k| match acc.data_type() {
                gltf_reader::accessor::DataType::I16 => {
                    (i16::from_le_bytes([b[2 * k], b[2 * k + 1]]) as f32 / 32767.0).max(-1.0)
                }
                gltf_reader::accessor::DataType::I8 => (b[k] as i8 as f32 / 127.0).max(-1.0),
                t => panic!("unexpected {t:?}"),
            })
        })
        .collect()
}

#[test]
fn surfaces_dequantise_to_the_meshes_and_can_be_left_out() {
    let sol = preset("arm-24fps");
    let mut mesher = Mesher::default();
    let bytes = to_bytes(&sol, &GltfOptions::default(), &mut mesher).unwrap();
    let g = Gltf::from_slice_without_validation(&bytes).unwrap();
    let blob = g.blob.as_deref().unwrap();
    let scene = g.document.default_scene().unwrap();
    for (name, which) in [("surface_g", Which::G), ("surface_q", Which::Q)] {
        let want = sol.mesh(&mut mesher, which).unwrap();
        let node = scene.nodes().find(|n| n.name() == Some(name)).unwrap();
        let m = local(&node);
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        let pos = dequantise(&prim.get(&gltf_reader::Semantic::Positions).unwrap(), blob);
        let nrm = dequantise(&prim.get(&gltf_reader::Semantic::Normals).unwrap(), blob);
        assert_eq!(pos.len() * 3, want.positions.len());
        let (lo, hi) = (sol.scene.bounds[0], sol.scene.bounds[1]);
        // One quantisation step of the largest half extent: h/32767 ≤ |box|/65534.
        let step = (hi - lo).max_element() as f32 / 65534.0;
        let (mut pe, mut ne, mut le) = (0.0f32, 0.0f32, 0.0f32);
        for (i, (p, n)) in pos.iter().zip(&nrm).enumerate() {
            let w = &want.positions[3 * i..3 * i + 3];
            let wn = &want.normals[3 * i..3 * i + 3];
            let got = m.transform_point3(Vec3::from(*p));
            pe = pe.max(got.distance(Vec3::new(w[0], w[2], -w[1])));
            let n = Vec3::from(*n);
            le = le.max((n.length() - 1.0).abs());
            ne = ne.max(n.normalize().angle_between(Vec3::new(wn[0], wn[2], -wn[1])));
        }
        assert!(pe <= 0.51 * step * 3f32.sqrt(), "{name}: position error {pe} vs step {step}");
        // Rounding each component to 1/127 moves a unit normal by at most √3/254.
        let bound = 3f32.sqrt() / 254.0;
        assert!(ne <= bound.asin() + 1e-6, "{name}: normal error {}°", ne.to_degrees());
        assert!(le <= bound + 1e-6, "{name}: normal length off by {le}");
        let idx: Vec<u32> = prim.reader(|_| Some(blob)).read_indices().unwrap().into_u32().collect();
        assert_eq!(idx, want.indices);
        eprintln!("{name}: {} vertices, position error {pe:e} (step {step:e}), normal error {:.3}°, length error {le:e}", pos.len(), ne.to_degrees());
    }
    let bare = to_bytes(&sol, &GltfOptions { surfaces: false }, &mut mesher).unwrap();
    let g = Gltf::from_slice(&bare).expect("valid without extensions");
    assert!(g.document.nodes().all(|n| !n.name().unwrap_or("").starts_with("surface")));
    assert!(g.document.extensions_required().next().is_none());
    assert!(bare.len() * 5 < bytes.len(), "{} vs {}", bare.len(), bytes.len());
}

#[test]
fn glb_container_is_well_formed() {
    let sol = preset("sphere-plane");
    let bytes = to_bytes(&sol, &GltfOptions { surfaces: false }, &mut Mesher::default()).unwrap();
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), bytes.len());
    let json_len = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let bin_at = 20 + json_len;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + u32_at(bin_at), bytes.len());
    let v: serde_json::Value = serde_json::from_slice(&bytes[20..bin_at]).unwrap();
    assert_eq!(v["asset"]["version"], "2.0");
    assert_eq!(v["buffers"][0]["byteLength"].as_u64().unwrap() as usize, u32_at(bin_at));
}
