//! The scene's `speed` object: `{"interp": "linear" | "catmull-rom" | "kochanek-bartels",
//! "knots": [[t, v], …]}` (a Kochanek–Bartels knot may be `[t, v, tension, continuity, bias]`),
//! read into a [`SpeedProfile`] (eq. 6 of the paper). Errors name `speed`, `speed.interp`,
//! `speed.knots` or the knot `speed.knots[i]`; the profile's own checks (at least one knot, times
//! strictly increasing) are [`SpeedProfile::new`]'s, with the fields it names.

use super::fields::{check_keys, number, object, short, type_name};
use crate::speed::{Interp, Knot, SpeedProfile, MAX_KNOTS};
use crate::Error;
use serde_json::Value;

/// Read `speed` (see the module documentation).
pub(crate) fn parse_speed(v: &Value) -> Result<SpeedProfile, Error> {
    let m = object(v, "speed")?;
    check_keys(m, "speed", &["interp", "knots"])?;
    let interp = match m.get("interp") {
        None => Interp::Linear,
        Some(Value::String(s)) => Interp::parse(s).ok_or_else(|| {
            Error::at(
                "speed.interp",
                format!("unknown interp '{s}' (use linear, catmull-rom or kochanek-bartels)"),
            )
        })?,
        Some(v) => return Err(Error::at("speed.interp", format!("expected a string, got {}", type_name(v)))),
    };
    let kv = m.get("knots").ok_or_else(|| Error::at("speed.knots", "missing"))?;
    let ka = kv.as_array().ok_or_else(|| {
        Error::at("speed.knots", format!("expected an array of [t, v], got {}", type_name(kv)))
    })?;
    if ka.len() > MAX_KNOTS {
        return Err(Error::at("speed.knots", format!("{} knots, the limit is {MAX_KNOTS}", ka.len())));
    }
    let mut knots = Vec::with_capacity(ka.len());
    for (i, k) in ka.iter().enumerate() {
        let field = format!("speed.knots[{i}]");
        let arr =
            k.as_array().ok_or_else(|| Error::at(&field, format!("expected [t, v], got {}", short(k))))?;
        let want = if interp == Interp::KochanekBartels { "2 or 5" } else { "2" };
        let ok_len = arr.len() == 2 || (interp == Interp::KochanekBartels && arr.len() == 5);
        if !ok_len {
            let form = if interp == Interp::KochanekBartels {
                "[t, v] or [t, v, tension, continuity, bias]"
            } else {
                "[t, v]"
            };
            return Err(Error::at(&field, format!("expected {want} numbers {form}, got {}", short(k))));
        }
        let nums: Vec<f64> = arr.iter().map(|x| number(x, &field)).collect::<Result<_, _>>()?;
        let mut knot = Knot::new(nums[0], nums[1]);
        if nums.len() == 5 {
            knot.tension = nums[2];
            knot.continuity = nums[3];
            knot.bias = nums[4];
        }
        knots.push(knot);
    }
    SpeedProfile::new(interp, knots)
}
