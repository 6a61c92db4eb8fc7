//! The scene file: one JSON format for the CLI, the page's import/export and share links.
//!
//! ```json
//! {"version": 1,
//!  "surfaces": {"g": "x^2 + y^2 + z^2 - r^2", "q": "z - 0.6"},
//!  "params": {"r": 1},
//!  "start": [0.8, 0, 0.6], "reverse": false,
//!  "speed": {"interp": "linear", "knots": [[0, 0.5], [2, 1.5]]},
//!  "fps": 24, "duration": 2, "method": "exact",
//!  "bounds": [[-1.5, -1.5, -1.5], [1.5, 1.5, 1.5]]}
//! ```
//! Only `surfaces`, `start` and `speed` are required. Defaults: `version` 1, `params` none,
//! `reverse` false, `fps` 24, `duration` the last knot's time, `method` "exact", `resolution`
//! (mesh cells per axis) 48, `bounds` the cube [−h, h]³ with h = 1.5·max(1, |start|∞), and `arm`
//! placed automatically (see [`crate::ik::ArmConfig::auto`]). Any other key is an error naming
//! it, so typos are caught. Every error is one line that starts with the field's path.
//!
//! # Keys
//! | key | value |
//! |---|---|
//! | `version` | 1 |
//! | `surfaces` | `{"g": expr, "q": expr}`: the curve g = q = 0 (eq. 1), each at most [`crate::expr::MAX_EXPR_LEN`] characters |
//! | `params` | `{name: number}`, at most [`MAX_PARAMS`]; a name is a letter then letters, digits or `_`, not `x`, `y`, `z`, `pi`, `e` or a function |
//! | `start` | `[x, y, z]`, near the curve |
//! | `reverse` | `true` to travel against k of eq. (3) instead of along it |
//! | `speed` | `{"interp": "linear" \| "catmull-rom" \| "kochanek-bartels", "knots": [[t, v], …]}` (eq. 6; Kochanek–Bartels knots may be `[t, v, tension, continuity, bias]`), 1 to [`crate::speed::MAX_KNOTS`] knots, times strictly increasing |
//! | `fps` | in (0, 1000] |
//! | `duration` | seconds, > 0; duration·fps at most [`MAX_FRAMES`] frames |
//! | `method` | `"exact"`, `"taylor"` or `"taylor-projected"` |
//! | `bounds` | `[[xmin, ymin, zmin], [xmax, ymax, zmax]]`, each min < max, at most 1e6 across; or `"auto"`: fitted to the curve the motion runs on ([`auto`]) |
//! | `resolution` | an integer from 2 to [`crate::mesh::MAX_RESOLUTION`] |
//! | `arm` | `"auto"` (the same as leaving it out: placed automatically), or the arm (section 2.4 of the paper), see [`ArmConfig::from_json`]: `base`, `lengths` (required), `pole`, `pole_is_point`, `hand`, `hand_dir`, `limits` `{elbow, shoulder_cone, wrist_cone}`, `soft`, `rest_dir` |
//! | `limits` | kinematic limits, each optional and positive ([`crate::motion_limits::Limits`]): `speed`, `tangential_acceleration`, `normal_acceleration`, `acceleration` (\|p̈\|), `jerk` (\|d³p/dt³\|), `axis_speed` and `axis_acceleration` (`[x, y, z]`), `joint_speed` (deg/s) and `joint_acceleration` (deg/s²) for every joint channel. `velocurve fit` writes its result as a `kochanek-bartels` profile whose tensions and biases make it the fitted C¹ piecewise cubic v(t) (knots (tᵢ, vᵢ) with v̇(tᵢ) chosen; see [`crate::topp`]), or a `linear` one without `jerk` |
//!
//! # Errors
//! Every error is a [`crate::Error`] whose [`field`](crate::Error::field) is the path of the
//! offending value (`fps`, `speed.knots[1]`, `surfaces.g`, `arm.limits.elbow`; `scene` for the
//! text as a whole), and which displays as `field: message`. Errors found while sampling
//! have the field `start` when the start cannot be used (`start: point … is not near the
//! curve`), and none when they are about a frame (`frame n: …`).
//!
//! # Files
//! `mod.rs`: [`Scene`], the top-level keys and the scene's methods; `fields.rs`: the JSON helpers
//! shared by the whole parser; `speed_field.rs`: `speed`; `limits_field.rs`: `limits`; `arm.rs`:
//! `arm` ([`ArmConfig::from_json`], [`ArmConfig::to_json`]).

mod arm;
pub mod auto;
mod fields;
mod limits_field;
mod speed_field;
#[cfg(test)]
mod tests;

use crate::curve::Curve;
use crate::ik::ArmConfig;
use crate::mesh::{check_resolution, MAX_RESOLUTION};
use crate::motion_limits::Limits;
use crate::sampler::{Method, SampleSpec, Timing};
use crate::speed::{Interp, SpeedProfile};
use crate::surface::{EvalCounts, Surface};
use crate::Error;
use fields::{check_keys, expr_text, number, object, short, type_name, vec3};
use glam::DVec3;
use limits_field::{limits_json, parse_limits};
use serde_json::{json, Map, Value};
use speed_field::parse_speed;

/// Largest scene text accepted, in bytes.
pub const MAX_SCENE_BYTES: usize = 1 << 20;
/// Most named parameters.
pub const MAX_PARAMS: usize = 64;
/// Most frames per sequence (N).
pub const MAX_FRAMES: usize = 100_000;
/// Default mesh resolution.
pub const DEFAULT_RESOLUTION: u32 = 48;

/// A validated scene, with its curve compiled once ([`Scene::curve`]).
///
/// g, q and params are read-only (their accessors): the compiled curve is made from them when
/// the scene is parsed. The other fields may be changed freely.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    g: String,
    q: String,
    params: Vec<(String, f64)>,
    pub start: DVec3,
    pub reverse: bool,
    pub speed: SpeedProfile,
    pub fps: f64,
    pub duration: f64,
    pub method: Method,
    pub bounds: [DVec3; 2],
    /// `Some` when `bounds` was `"auto"`: the box was fitted to the curve ([`auto::auto_bounds`]).
    pub auto_bounds: Option<auto::AutoBox>,
    pub resolution: u32,
    /// The arm; `None` places it automatically ([`ArmConfig::auto`]).
    pub arm: Option<ArmConfig>,
    /// Kinematic limits (`limits`), checked by `velocurve sample` and honoured by `velocurve fit`.
    pub limits: Option<Limits>,
    /// g = q = 0 compiled from `g`, `q` and `params` (eq. 1).
    compiled: Compiled,
}

/// The compiled curve of a scene's g, q and params. Equal when the texts and params it was
/// compiled from are (which [`Scene`]'s other fields compare), so it compares equal always.
#[derive(Clone, Debug)]
struct Compiled(Curve);

impl PartialEq for Compiled {
    fn eq(&self, _: &Compiled) -> bool {
        true
    }
}

impl Scene {
    /// Parse and validate scene text (JSON).
    pub fn from_json_str(text: &str) -> Result<Scene, Error> {
        if text.len() > MAX_SCENE_BYTES {
            return Err(Error::at(
                "scene",
                format!("file is {} bytes, the limit is {MAX_SCENE_BYTES}", text.len()),
            ));
        }
        let v: Value =
            serde_json::from_str(text).map_err(|e| Error::at("scene", format!("invalid JSON: {e}")))?;
        Scene::from_value(&v)
    }

    /// Validate a parsed JSON value. Also compiles both expressions, so that an error in them
    /// is reported here.
    pub fn from_value(v: &Value) -> Result<Scene, Error> {
        Scene::from_value_counted(v, &mut EvalCounts::default())
    }

    /// [`Scene::from_value`], adding its compilations to `counts` (one per expression it
    /// compiles: g and q).
    pub fn from_value_counted(v: &Value, counts: &mut EvalCounts) -> Result<Scene, Error> {
        let m = object(v, "scene")?;
        check_keys(
            m,
            "scene",
            &[
                "version",
                "surfaces",
                "params",
                "start",
                "reverse",
                "speed",
                "fps",
                "duration",
                "method",
                "bounds",
                "resolution",
                "arm",
                "limits",
            ],
        )?;
        if let Some(ver) = m.get("version") {
            if ver.as_f64() != Some(1.0) {
                return Err(Error::at("version", format!("only version 1 is supported, got {}", short(ver))));
            }
        }
        let surfaces =
            object(m.get("surfaces").ok_or_else(|| Error::at("surfaces", "missing"))?, "surfaces")?;
        check_keys(surfaces, "surfaces", &["g", "q"])?;
        let g = expr_text(surfaces.get("g"), "surfaces.g")?;
        let q = expr_text(surfaces.get("q"), "surfaces.q")?;

        let mut params = Vec::new();
        if let Some(pv) = m.get("params") {
            let pm = object(pv, "params")?;
            if pm.len() > MAX_PARAMS {
                return Err(Error::at(
                    "params",
                    format!("{} parameters, the limit is {MAX_PARAMS}", pm.len()),
                ));
            }
            for (name, val) in pm {
                let field = format!("params.{}", name.chars().take(40).collect::<String>());
                let valid = name.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
                    && name.chars().all(|c| c.is_alphanumeric() || c == '_')
                    && name.chars().count() <= 32;
                if !valid {
                    return Err(Error::at(
                        &field,
                        "a parameter name is a letter then letters, digits or '_'",
                    ));
                }
                if ["x", "y", "z", "pi", "e"].contains(&name.as_str()) || crate::expr::is_function(name) {
                    return Err(Error::at(&field, format!("'{name}' is reserved and cannot be a parameter")));
                }
                params.push((name.clone(), number(val, &field)?));
            }
        }

        let start = vec3(m.get("start").ok_or_else(|| Error::at("start", "missing"))?, "start")?;
        let reverse = match m.get("reverse") {
            None => false,
            Some(Value::Bool(b)) => *b,
            Some(v) => return Err(Error::at("reverse", format!("expected true or false, got {}", short(v)))),
        };

        let speed = parse_speed(m.get("speed").ok_or_else(|| Error::at("speed", "missing"))?)?;

        let fps = match m.get("fps") {
            None => 24.0,
            Some(v) => {
                let f = number(v, "fps")?;
                if !(f > 0.0 && f <= 1000.0) {
                    return Err(Error::at("fps", format!("must be in (0, 1000], got {}", short(v))));
                }
                f
            }
        };
        let duration = match m.get("duration") {
            None => {
                let d = speed.t_range().1;
                if !(d > 0.0) {
                    return Err(Error::at(
                        "duration",
                        "missing, and the last knot's time is not positive; give a duration",
                    ));
                }
                d
            }
            Some(v) => {
                let d = number(v, "duration")?;
                if !(d > 0.0) {
                    return Err(Error::at("duration", format!("must be positive, got {}", short(v))));
                }
                d
            }
        };
        let frames = (duration * fps).round();
        if frames > MAX_FRAMES as f64 {
            return Err(Error::at(
                "duration",
                format!("{duration} s at {fps} fps is {frames} frames, the limit is {MAX_FRAMES}"),
            ));
        }
        let method = match m.get("method") {
            None => Method::Exact,
            Some(Value::String(s)) => Method::parse(s).ok_or_else(|| {
                Error::at("method", format!("unknown method '{s}' (use exact, taylor or taylor-projected)"))
            })?,
            Some(v) => return Err(Error::at("method", format!("expected a string, got {}", type_name(v)))),
        };
        let default_box = || {
            let h = 1.5 * start.abs().max_element().max(1.0);
            [DVec3::splat(-h), DVec3::splat(h)]
        };
        let wants_auto = m.get("bounds").is_some_and(|v| v.as_str() == Some("auto"));
        let bounds = match m.get("bounds") {
            None => default_box(),
            // Fitted to the curve once it is compiled (below).
            Some(Value::String(s)) if s == "auto" => default_box(),
            Some(v) => {
                let a = v.as_array().filter(|a| a.len() == 2).ok_or_else(|| {
                    Error::at(
                        "bounds",
                        format!(
                            "expected \"auto\" or [[xmin, ymin, zmin], [xmax, ymax, zmax]], got {}",
                            short(v)
                        ),
                    )
                })?;
                let lo = vec3(&a[0], "bounds[0]")?;
                let hi = vec3(&a[1], "bounds[1]")?;
                if !(lo.cmplt(hi).all()) {
                    return Err(Error::at("bounds", "each minimum must be less than its maximum"));
                }
                if (hi - lo).max_element() > 1e6 {
                    return Err(Error::at("bounds", "the box is larger than 1e6 units"));
                }
                [lo, hi]
            }
        };
        let resolution = match m.get("resolution") {
            None => DEFAULT_RESOLUTION,
            Some(v) => match v.as_u64() {
                Some(r) => check_resolution(r)?,
                None => {
                    return Err(Error::at(
                        "resolution",
                        format!("must be an integer from 2 to {MAX_RESOLUTION}, got {}", short(v)),
                    ))
                }
            },
        };
        let arm = match m.get("arm") {
            None => None,
            Some(Value::String(s)) if s == "auto" => None,
            Some(v) => Some(ArmConfig::from_json(v)?),
        };
        let limits = m.get("limits").map(parse_limits).transpose()?;
        // Compiling reports expression errors now, and is done once per scene.
        let compiled = Compiled(compile(&g, &q, &params, counts)?);
        let (bounds, auto_bounds) = if wants_auto {
            let reach = auto::reach(&speed, Timing { fps, duration });
            match auto::auto_bounds(&compiled.0, start, reach) {
                Ok((b, info)) => (b, Some(info)),
                // The start is off the curve or singular: sampling says so, with the reason.
                Err(_) => (bounds, Some(auto::AutoBox { closed: false, clipped: true })),
            }
        } else {
            (bounds, None)
        };
        Ok(Scene {
            g,
            q,
            params,
            start,
            reverse,
            speed,
            fps,
            duration,
            method,
            bounds,
            auto_bounds,
            resolution,
            arm,
            limits,
            compiled,
        })
    }

    /// The normalised JSON form (every key present); `from_value(to_json())` round-trips.
    pub fn to_json(&self) -> Value {
        let params: Map<String, Value> = self.params.iter().map(|(k, v)| (k.clone(), json!(v))).collect();
        let knots: Vec<Value> = self
            .speed
            .knots()
            .iter()
            .map(|k| match self.speed.interp() {
                Interp::KochanekBartels => json!([k.t, k.v, k.tension, k.continuity, k.bias]),
                _ => json!([k.t, k.v]),
            })
            .collect();
        let mut v = json!({
            "version": 1,
            "surfaces": {"g": self.g, "q": self.q},
            "params": params,
            "start": self.start.to_array(),
            "reverse": self.reverse,
            "speed": {"interp": self.speed.interp().name(), "knots": knots},
            "fps": self.fps,
            "duration": self.duration,
            "method": self.method.name(),
            "bounds": if self.auto_bounds.is_some() {
                json!("auto")
            } else {
                json!([self.bounds[0].to_array(), self.bounds[1].to_array()])
            },
            "resolution": self.resolution,
        });
        if let Some(arm) = &self.arm {
            v["arm"] = arm.to_json();
        }
        if let Some(l) = &self.limits {
            v["limits"] = limits_json(l);
        }
        v
    }

    /// The expression of surface g.
    pub fn g(&self) -> &str {
        &self.g
    }

    /// The expression of surface q.
    pub fn q(&self) -> &str {
        &self.q
    }

    /// The named parameters, in the order of the scene file.
    pub fn params(&self) -> &[(String, f64)] {
        &self.params
    }

    /// The curve g = q = 0 (eq. 1), compiled when the scene was parsed.
    pub fn curve(&self) -> &Curve {
        &self.compiled.0
    }

    /// Longest exact-march substep: a tenth of the box diagonal.
    pub fn max_step(&self) -> f64 {
        0.1 * (self.bounds[1] - self.bounds[0]).length()
    }

    pub fn timing(&self) -> Timing {
        Timing { fps: self.fps, duration: self.duration }
    }

    /// What the sampler needs of the scene: its curve, start, direction, speed, timing, method
    /// and [`Scene::max_step`].
    pub fn sample_spec(&self) -> SampleSpec<'_> {
        SampleSpec {
            curve: self.curve(),
            start: self.start,
            reverse: self.reverse,
            speed: &self.speed,
            timing: self.timing(),
            method: self.method,
            max_step: self.max_step(),
        }
    }
}

/// Compile g and q with `params` into the curve g = q = 0 (eq. 1), counting each compilation in
/// `counts`.
fn compile(g: &str, q: &str, params: &[(String, f64)], counts: &mut EvalCounts) -> Result<Curve, Error> {
    let p: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    counts.compiles += 1;
    let g = Surface::parse(g, &p).map_err(|e| Error::at("surfaces.g", e))?;
    counts.compiles += 1;
    let q = Surface::parse(q, &p).map_err(|e| Error::at("surfaces.q", e))?;
    if g.expr().is_constant() {
        return Err(Error::at("surfaces.g", "does not depend on x, y or z"));
    }
    if q.expr().is_constant() {
        return Err(Error::at("surfaces.q", "does not depend on x, y or z"));
    }
    Ok(Curve::new(g, q))
}
