//! The scene's `limits` object: `{"speed": 1.5, "tangential_acceleration": 2,
//! "normal_acceleration": 1, "acceleration": 2.5, "jerk": 10, "axis_speed": [1, 0.8, 1],
//! "axis_acceleration": [1.5, 1, 1], "joint_speed": 120, "joint_acceleration": 600}`, every key
//! optional, every number positive and finite, read into [`Limits`]. Errors name the key
//! (`limits.jerk: must be positive, got -1`).

use super::fields::{check_keys, number, object, short};
use crate::motion_limits::{LimitKind, Limits};
use crate::Error;
use serde_json::{json, Map, Value};

fn positive(v: &Value, field: &str) -> Result<f64, Error> {
    let x = number(v, field)?;
    if !(x > 0.0) {
        return Err(Error::at(field, format!("must be positive, got {}", short(v))));
    }
    Ok(x)
}

fn positive3(v: &Value, field: &str) -> Result<[f64; 3], Error> {
    let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(|| {
        Error::at(field, format!("expected 3 positive numbers [x, y, z], got {}", short(v)))
    })?;
    Ok([positive(&a[0], field)?, positive(&a[1], field)?, positive(&a[2], field)?])
}

/// Read `limits` (see the module documentation).
pub(crate) fn parse_limits(v: &Value) -> Result<Limits, Error> {
    let m = object(v, "limits")?;
    let names: Vec<&str> = LimitKind::ALL.iter().map(|k| k.name()).collect();
    check_keys(m, "limits", &names)?;
    let f = |k: LimitKind| format!("limits.{}", k.name());
    let one = |k: LimitKind| m.get(k.name()).map(|v| positive(v, &f(k))).transpose();
    let three = |k: LimitKind| m.get(k.name()).map(|v| positive3(v, &f(k))).transpose();
    Ok(Limits {
        speed: one(LimitKind::Speed)?,
        tangential_acceleration: one(LimitKind::TangentialAcceleration)?,
        normal_acceleration: one(LimitKind::NormalAcceleration)?,
        acceleration: one(LimitKind::Acceleration)?,
        jerk: one(LimitKind::Jerk)?,
        axis_speed: three(LimitKind::AxisSpeed)?,
        axis_acceleration: three(LimitKind::AxisAcceleration)?,
        joint_speed: one(LimitKind::JointSpeed)?,
        joint_acceleration: one(LimitKind::JointAcceleration)?,
    })
}

/// The `limits` object of `l`, the keys set in documentation order.
pub(crate) fn limits_json(l: &Limits) -> Value {
    let mut m = Map::new();
    let mut put = |k: LimitKind, v: Option<Value>| {
        if let Some(v) = v {
            m.insert(k.name().to_string(), v);
        }
    };
    put(LimitKind::Speed, l.speed.map(|x| json!(x)));
    put(LimitKind::TangentialAcceleration, l.tangential_acceleration.map(|x| json!(x)));
    put(LimitKind::NormalAcceleration, l.normal_acceleration.map(|x| json!(x)));
    put(LimitKind::Acceleration, l.acceleration.map(|x| json!(x)));
    put(LimitKind::Jerk, l.jerk.map(|x| json!(x)));
    put(LimitKind::AxisSpeed, l.axis_speed.map(|x| json!(x)));
    put(LimitKind::AxisAcceleration, l.axis_acceleration.map(|x| json!(x)));
    put(LimitKind::JointSpeed, l.joint_speed.map(|x| json!(x)));
    put(LimitKind::JointAcceleration, l.joint_acceleration.map(|x| json!(x)));
    Value::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let text = r#"{"speed": 1.5, "tangential_acceleration": 2, "normal_acceleration": 1,
            "acceleration": 2.5, "jerk": 10, "axis_speed": [1, 0.8, 1], "axis_acceleration": [1.5, 1, 1],
            "joint_speed": 120, "joint_acceleration": 600}"#;
        let v: Value = serde_json::from_str(text).unwrap();
        let l = parse_limits(&v).unwrap();
        assert_eq!(l.axis_speed, Some([1.0, 0.8, 1.0]));
        assert_eq!(l.jerk, Some(10.0));
        assert_eq!(parse_limits(&limits_json(&l)).unwrap(), l);
        assert_eq!(
            limits_json(&l).to_string(),
            serde_json::to_string(&serde_json::from_str::<Value>(&limits_json(&l).to_string()).unwrap())
                .unwrap()
        );
        let err = |t: &str| parse_limits(&serde_json::from_str(t).unwrap()).unwrap_err().to_string();
        assert_eq!(err(r#"{"jerk": -1}"#), "limits.jerk: must be positive, got -1");
        assert_eq!(err(r#"{"speed": 0}"#), "limits.speed: must be positive, got 0");
        assert_eq!(
            err(r#"{"axis_speed": [1, 2]}"#),
            "limits.axis_speed: expected 3 positive numbers [x, y, z], got [1,2]"
        );
        assert_eq!(err(r#"{"axis_speed": [1, 0, 2]}"#), "limits.axis_speed: must be positive, got 0");
        assert_eq!(err(r#"{"sped": 1}"#), "limits: unknown key 'sped' (did you mean 'speed'?)");
        assert_eq!(err(r#"[1]"#), "limits: expected an object, got an array");
        assert_eq!(err(r#"{"jerk": "fast"}"#), "limits.jerk: expected a number, got \"fast\"");
        assert!(parse_limits(&serde_json::json!({})).unwrap().is_empty());
    }
}
