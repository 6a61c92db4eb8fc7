//! The scene's `arm` object (the paper's arm, section 2.4): reading it into an [`ArmConfig`] and
//! writing one back. The values are judged by the checks of [`ArmConfig::validate`], so a parsed
//! arm satisfies the invariant documented on [`ArmConfig`].

use super::fields::{check_keys, numbers, point3, show};
use crate::ik::{check, ArmConfig, HandMode};
use crate::Error;
use glam::DVec3;
use serde_json::{json, Map, Value};

const KEYS: [&str; 9] =
    ["base", "lengths", "pole", "pole_is_point", "hand", "hand_dir", "limits", "soft", "rest_dir"];
const LIMIT_KEYS: [&str; 3] = ["elbow", "shoulder_cone", "wrist_cone"];

/// `v` as an object with only `keys` ("expected an object, got …" with [`show`] otherwise).
fn object<'a>(v: &'a Value, field: &str, keys: &[&str]) -> Result<&'a Map<String, Value>, Error> {
    let obj =
        v.as_object().ok_or_else(|| Error::at(field, format!("expected an object, got {}", show(v))))?;
    check_keys(obj, field, keys)?;
    Ok(obj)
}

impl ArmConfig {
    /// The scene's `arm` object: keys `base` `[x, y, z]` and `lengths` `[upper, fore, hand]`
    /// (required), `pole` `[x, y, z]`, `pole_is_point`, `hand` (`"tangent"` | `"fixed"` |
    /// `"frenet"`), `hand_dir` `[x, y, z]` (required iff hand = "fixed"), `limits`
    /// `{"elbow": [min, max], "shoulder_cone": deg, "wrist_cone": deg}`, `soft` in 0..=1, and
    /// `rest_dir` `[x, y, z]`; defaults as in [`ArmConfig::new`]. The result is valid
    /// ([`ArmConfig::validate`]).
    ///
    /// Errors name the field (`arm.lengths`, `arm.limits.elbow`, …) as [`Error::field`]; an
    /// unknown key in `arm` or `arm.limits` is an error at that object, with a "did you mean"
    /// hint as elsewhere in the scene file. Fields are checked in the order above.
    pub fn from_json(v: &Value) -> Result<ArmConfig, Error> {
        let obj = object(v, "arm", &KEYS)?;
        let base = point3(
            obj.get("base").ok_or_else(|| Error::at("arm.base", "missing, expected [x, y, z]"))?,
            "arm.base",
        )?;
        let lv = obj
            .get("lengths")
            .ok_or_else(|| Error::at("arm.lengths", "missing, expected [upper, fore, hand]"))?;
        let lengths = match numbers(lv).as_deref() {
            Some(&[a, b, c]) => [a, b, c],
            _ => {
                return Err(Error::at(
                    "arm.lengths",
                    format!("expected 3 positive numbers, got {}", show(lv)),
                ))
            }
        };
        check::lengths(lengths)?;
        let mut cfg = ArmConfig::new(base, lengths);
        if let Some(x) = obj.get("pole_is_point") {
            cfg.pole_is_point = x.as_bool().ok_or_else(|| {
                Error::at("arm.pole_is_point", format!("expected true or false, got {}", show(x)))
            })?;
        }
        if let Some(x) = obj.get("pole") {
            cfg.pole = point3(x, "arm.pole")?;
        }
        check::pole(cfg.pole, cfg.pole_is_point, base)?;
        if let Some(x) = obj.get("hand") {
            cfg.hand = match x.as_str() {
                Some("tangent") => HandMode::Tangent,
                Some("fixed") => HandMode::Fixed,
                Some("frenet") => HandMode::Frenet,
                _ => {
                    return Err(Error::at(
                        "arm.hand",
                        format!(r#"expected "tangent", "fixed" or "frenet", got {}"#, show(x)),
                    ))
                }
            };
        }
        match (obj.get("hand_dir"), cfg.hand) {
            (Some(x), HandMode::Fixed) => cfg.hand_dir = direction(x, "arm.hand_dir")?,
            (None, HandMode::Fixed) => {
                return Err(Error::at("arm.hand_dir", r#"required when arm.hand is "fixed""#))
            }
            (Some(_), _) => {
                return Err(Error::at("arm.hand_dir", r#"only allowed when arm.hand is "fixed""#))
            }
            (None, _) => {}
        }
        if let Some(x) = obj.get("rest_dir") {
            cfg.rest_dir = direction(x, "arm.rest_dir")?;
        }
        if let Some(x) = obj.get("soft") {
            let s = x
                .as_f64()
                .ok_or_else(|| Error::at("arm.soft", format!("expected a number, got {}", show(x))))?;
            check::soft(s)?;
            cfg.soft = s;
        }
        if let Some(lv) = obj.get("limits") {
            let lim = object(lv, "arm.limits", &LIMIT_KEYS)?;
            if let Some(x) = lim.get("elbow") {
                let elbow = match numbers(x).as_deref() {
                    Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() => [lo, hi],
                    _ => {
                        return Err(Error::at(
                            "arm.limits.elbow",
                            format!("expected [min, max] in degrees, got {}", show(x)),
                        ))
                    }
                };
                check::elbow(elbow)?;
                cfg.limits.elbow = elbow;
            }
            for (key, slot) in
                [("shoulder_cone", &mut cfg.limits.shoulder_cone), ("wrist_cone", &mut cfg.limits.wrist_cone)]
            {
                if let Some(x) = lim.get(key) {
                    let deg = x.as_f64().ok_or_else(|| {
                        Error::at(
                            &format!("arm.limits.{key}"),
                            format!("expected a number of degrees, got {}", show(x)),
                        )
                    })?;
                    check::cone(key, deg)?;
                    *slot = deg;
                }
            }
        }
        debug_assert_eq!(cfg.validate(), Ok(()));
        Ok(cfg)
    }

    /// Every field, in the form [`ArmConfig::from_json`] reads (`hand_dir` only for "fixed").
    pub fn to_json(&self) -> Value {
        let v3 = |v: DVec3| json!([v.x, v.y, v.z]);
        let hand = match self.hand {
            HandMode::Tangent => "tangent",
            HandMode::Fixed => "fixed",
            HandMode::Frenet => "frenet",
        };
        let mut v = json!({
            "base": v3(self.base), "lengths": self.lengths, "pole": v3(self.pole),
            "pole_is_point": self.pole_is_point, "hand": hand,
            "limits": {"elbow": self.limits.elbow, "shoulder_cone": self.limits.shoulder_cone,
                       "wrist_cone": self.limits.wrist_cone},
            "soft": self.soft, "rest_dir": v3(self.rest_dir),
        });
        if self.hand == HandMode::Fixed {
            v["hand_dir"] = v3(self.hand_dir);
        }
        v
    }
}

/// A direction (`arm.hand_dir`, `arm.rest_dir`): [`point3`], then non-zero ([`check::direction`]).
fn direction(v: &Value, field: &str) -> Result<DVec3, Error> {
    let d = point3(v, field)?;
    check::direction(field, d)?;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_json_reads_defaults_and_reports_errors() {
        let cfg = ArmConfig::from_json(&json!({"base": [0, 1, 2], "lengths": [1, 0.8, 0.2]})).unwrap();
        assert_eq!(cfg, ArmConfig::new(DVec3::new(0.0, 1.0, 2.0), [1.0, 0.8, 0.2]));
        let full = json!({"base": [0, 0, 0], "lengths": [1, 1, 0.3], "pole": [1, 2, 3], "pole_is_point": true,
            "hand": "fixed", "hand_dir": [0, 1, 0], "limits": {"elbow": [10, 120], "shoulder_cone": 90, "wrist_cone": 45},
            "soft": 0.25, "rest_dir": [0, -1, 0]});
        let cfg = ArmConfig::from_json(&full).unwrap();
        assert_eq!(ArmConfig::from_json(&cfg.to_json()), Ok(cfg.clone()));
        assert_eq!((cfg.hand, cfg.limits.elbow, cfg.soft), (HandMode::Fixed, [10.0, 120.0], 0.25));
        let err = |v: Value| ArmConfig::from_json(&v).unwrap_err().to_string();
        let cases = [
            (
                json!({"base": [0, 0, 0], "lengths": [1, -2, 0.3]}),
                "arm.lengths: expected 3 positive numbers, got [1, -2, 0.3]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 2, 0]}),
                "arm.lengths: expected 3 positive numbers, got [1, 2, 0]",
            ),
            (
                json!({"base": [0, 0, 0], "lenghts": [1, 2, 3]}),
                "arm: unknown key 'lenghts' (did you mean 'lengths'?)",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [40, 10]}}),
                "arm.limits.elbow: min 40 is greater than max 10",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [-5, 10]}}),
                "arm.limits.elbow: must lie within [0, 180] degrees, got [-5, 10]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbw": [0, 10]}}),
                "arm.limits: unknown key 'elbw' (did you mean 'elbow'?)",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"wrist_cone": 200}}),
                "arm.limits.wrist_cone: must be between 0 and 180 degrees, got 200",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"shoulder_cone": "x"}}),
                r#"arm.limits.shoulder_cone: expected a number of degrees, got "x""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "soft": 2}),
                "arm.soft: must be between 0 and 1, got 2",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "soft": true}),
                "arm.soft: expected a number, got true",
            ),
            (
                json!({"base": [0, 0], "lengths": [1, 1, 1]}),
                "arm.base: expected 3 finite numbers [x, y, z], got [0, 0]",
            ),
            (json!({"lengths": [1, 1, 1]}), "arm.base: missing, expected [x, y, z]"),
            (json!({"base": [0, 0, 0]}), "arm.lengths: missing, expected [upper, fore, hand]"),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed"}),
                r#"arm.hand_dir: required when arm.hand is "fixed""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand_dir": [1, 0, 0]}),
                r#"arm.hand_dir: only allowed when arm.hand is "fixed""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed", "hand_dir": [0, 0, 0]}),
                "arm.hand_dir: must be a non-zero direction, got [0, 0, 0]",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "tangnet"}),
                r#"arm.hand: expected "tangent", "fixed" or "frenet", got "tangnet""#,
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "pole": [0, 0, 0]}),
                "arm.pole: must be a non-zero direction, got [0, 0, 0]",
            ),
            (
                json!({"base": [1, 2, 3], "lengths": [1, 1, 1], "pole": [1, 2, 3], "pole_is_point": true}),
                "arm.pole: the pole point coincides with arm.base",
            ),
            (
                json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "pole_is_point": 1}),
                "arm.pole_is_point: expected true or false, got 1",
            ),
            (json!([1, 2]), "arm: expected an object, got [1, 2]"),
        ];
        for (v, want) in cases {
            assert_eq!(err(v), want);
        }
        // Never panics, always one line, whatever the value at whatever key.
        let mut deep = json!(1);
        for _ in 0..100 {
            deep = json!([deep]);
        }
        let weird = [
            json!(null),
            json!(true),
            json!("a\nb"),
            json!({"x": 1}),
            json!([]),
            json!([1e300, -1e300, 1]),
            deep,
            json!(-0.0),
            json!(u64::MAX),
        ];
        for key in [
            "base",
            "lengths",
            "pole",
            "pole_is_point",
            "hand",
            "hand_dir",
            "limits",
            "soft",
            "rest_dir",
            "zz",
        ] {
            for w in &weird {
                let mut v =
                    json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hand": "fixed", "hand_dir": [1, 0, 0]});
                v[key] = w.clone();
                if let Err(e) = ArmConfig::from_json(&v) {
                    assert!(e.field().is_some_and(|f| f.starts_with("arm")), "{e}");
                    let e = e.to_string();
                    assert!(!e.contains('\n') && e.starts_with("arm"), "{e}");
                }
                let mut v = json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {}});
                v["limits"][key] = w.clone();
                let _ = ArmConfig::from_json(&v);
            }
        }
    }

    #[test]
    fn errors_carry_the_field() {
        let field = |v: Value| ArmConfig::from_json(&v).unwrap_err();
        let e = field(json!({"base": [0, 0, 0], "lengths": [1, -2, 0.3]}));
        assert_eq!(
            (e.field(), e.message()),
            (Some("arm.lengths"), "expected 3 positive numbers, got [1, -2, 0.3]")
        );
        let e = field(json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [40, 10]}}));
        assert_eq!((e.field(), e.message()), (Some("arm.limits.elbow"), "min 40 is greater than max 10"));
        let e = field(json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "hnad": "fixed"}));
        assert_eq!((e.field(), e.message()), (Some("arm"), "unknown key 'hnad' (did you mean 'hand'?)"));
        let e = field(json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"wrist_cones": 9}}));
        assert_eq!(
            (e.field(), e.message()),
            (Some("arm.limits"), "unknown key 'wrist_cones' (did you mean 'wrist_cone'?)")
        );
        let e = field(json!({"base": [0, 0, 0], "lengths": [1, 1, 1], "pole_is_point": 1}));
        assert_eq!(e.field(), Some("arm.pole_is_point"));
    }

    /// `validate` words a hand-made bad value as the parser words the same value in JSON.
    #[test]
    fn validate_matches_the_parser() {
        let ok = ArmConfig::new(DVec3::ZERO, [1.0, 1.0, 1.0]);
        assert_eq!(ok.validate(), Ok(()));
        type Edit = fn(&mut ArmConfig);
        let cases: [(Edit, Value); 6] = [
            (|c| c.lengths = [1.0, -2.0, 0.3], json!({"lengths": [1, -2, 0.3]})),
            (|c| c.limits.elbow = [-5.0, 10.0], json!({"limits": {"elbow": [-5, 10]}})),
            (|c| c.limits.wrist_cone = 200.0, json!({"limits": {"wrist_cone": 200}})),
            (|c| c.soft = 2.0, json!({"soft": 2})),
            (|c| c.pole = DVec3::ZERO, json!({"pole": [0, 0, 0]})),
            (
                |c| (c.pole_is_point, c.pole) = (true, DVec3::ZERO),
                json!({"pole_is_point": true, "pole": [0, 0, 0]}),
            ),
        ];
        for (edit, patch) in cases {
            let mut cfg = ok.clone();
            edit(&mut cfg);
            let mut v = json!({"base": [0, 0, 0], "lengths": [1, 1, 1]});
            for (k, x) in patch.as_object().unwrap() {
                v[k] = x.clone();
            }
            assert_eq!(cfg.validate(), Err(ArmConfig::from_json(&v).unwrap_err()), "{patch}");
        }
        let mut bad = ok.clone();
        bad.lengths[1] = f64::NAN;
        assert_eq!(
            bad.validate().unwrap_err().to_string(),
            "arm.lengths: expected 3 positive numbers, got [1, NaN, 1]"
        );
        bad = ok.clone();
        bad.rest_dir = DVec3::splat(f64::INFINITY);
        assert_eq!(bad.validate().unwrap_err().field(), Some("arm.rest_dir"));
    }
}
