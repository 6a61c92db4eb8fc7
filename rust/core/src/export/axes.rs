//! Which scene axis is "up" in an exported file ([`Up`]), for the BVH and glTF writers.
//!
//! Scenes are z-up (the page draws them so). three.js, Blender's importers and glTF take y as
//! up; [`Up::Y`] turns a scene by −90° about x, (x, y, z) ↦ (x, z, −y), a rotation, so lengths,
//! angles and handedness are kept. Rotations are turned alike: q ↦ r·q·r⁻¹ with r = Rx(−90°).

use glam::{DQuat, DVec3};

/// Which scene axis a file's "up" is: the coordinates as they are (z-up, [`Up::Z`]) or turned so
/// that the scene's z is the file's y ([`Up::Y`]: (x, y, z) ↦ (x, z, −y), a rotation by −90°
/// about x, so lengths, angles and handedness are kept).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Up {
    /// The scene's coordinates unchanged (z is up).
    #[default]
    Z,
    /// y-up: (x, y, z) ↦ (x, z, −y), as three.js, Blender's importers and glTF expect.
    Y,
}

impl Up {
    /// `"z"` or `"y"`.
    pub fn parse(s: &str) -> Option<Up> {
        match s {
            "z" | "Z" => Some(Up::Z),
            "y" | "Y" => Some(Up::Y),
            _ => None,
        }
    }

    /// A point or direction in the file's axes.
    pub fn point(self, v: DVec3) -> DVec3 {
        match self {
            Up::Z => v,
            Up::Y => DVec3::new(v.x, v.z, -v.y),
        }
    }

    /// A rotation in the file's axes: r·q·r⁻¹, whose axis is `point(axis of q)` and whose angle
    /// is q's.
    pub fn rotation(self, q: DQuat) -> DQuat {
        let v = self.point(DVec3::new(q.x, q.y, q.z));
        DQuat::from_xyzw(v.x, v.y, v.z, q.w)
    }
}
