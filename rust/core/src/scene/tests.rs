//! The scene parser's tests: round trip, defaults, the errors' text and their fields.

use super::*;

const EXAMPLE: &str = r#"{"version": 1,
 "surfaces": {"g": "x^2 + y^2 + z^2 - r^2", "q": "z - 0.6"},
 "params": {"r": 1},
 "start": [0.8, 0, 0.6], "reverse": false,
 "speed": {"interp": "linear", "knots": [[0, 0.5], [2, 1.5]]},
 "fps": 24, "duration": 2, "method": "exact",
 "bounds": [[-1.5, -1.5, -1.5], [1.5, 1.5, 1.5]]}"#;

#[test]
fn example_parses_and_round_trips() {
    let s = Scene::from_json_str(EXAMPLE).unwrap();
    assert_eq!(s.fps, 24.0);
    assert_eq!(s.params, vec![("r".to_string(), 1.0)]);
    let again = Scene::from_value(&s.to_json()).unwrap();
    assert_eq!(s, again);
}

#[test]
fn defaults() {
    let s = Scene::from_json_str(
        r#"{"surfaces": {"g": "x^2+y^2+z^2-1", "q": "z-0.6"}, "start": [0.8, 0, 0.6],
            "speed": {"knots": [[0, 1], [3, 1]]}}"#,
    )
    .unwrap();
    assert_eq!((s.fps, s.duration, s.method, s.resolution), (24.0, 3.0, Method::Exact, 48));
    assert_eq!(s.bounds, [DVec3::splat(-1.5), DVec3::splat(1.5)]);
    assert!(!s.reverse);
}

fn err(text: &str) -> String {
    Scene::from_json_str(text).unwrap_err().to_string()
}

#[test]
fn errors_name_the_field() {
    let base = |extra: &str| {
        format!(
            r#"{{"surfaces": {{"g": "x^2+y^2+z^2-1", "q": "z-0.6"}}, "start": [0.8, 0, 0.6],
            "speed": {{"knots": [[0, 1], [3, 1]]}}{extra}}}"#
        )
    };
    assert_eq!(err(&base(r#", "fsp": 24"#)), "scene: unknown key 'fsp' (did you mean 'fps'?)");
    assert_eq!(err(&base(r#", "fps": -1"#)), "fps: must be in (0, 1000], got -1");
    assert_eq!(
        err(&base(r#", "method": "rk4""#)),
        "method: unknown method 'rk4' (use exact, taylor or taylor-projected)"
    );
    assert_eq!(
        err(&base(r#", "duration": 2000, "fps": 100"#)),
        "duration: 2000 s at 100 fps is 200000 frames, the limit is 100000"
    );
    assert_eq!(err(&base(r#", "resolution": 300"#)), "resolution: must be an integer from 2 to 256, got 300");
    assert_eq!(err(&base(r#", "params": {"x": 1}"#)), "params.x: 'x' is reserved and cannot be a parameter");
    assert_eq!(
        err(&base(r#", "bounds": [[0,0,0],[1,-1,1]]"#)),
        "bounds: each minimum must be less than its maximum"
    );
    assert_eq!(
        err(
            r#"{"surfaces": {"g": "x+sinn(x)", "q": "z"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1,1]]}}"#
        ),
        "surfaces.g: unknown function 'sinn' at column 3"
    );
    assert_eq!(
        err(
            r#"{"surfaces": {"g": "x", "q": "sin(x + (y)"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1,1]]}}"#
        ),
        "surfaces.q: expected ')' at column 12"
    );
    assert_eq!(
        err(r#"{"surfaces": {"g": "x + w", "q": "z"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1,1]]}}"#),
        "surfaces.g: unknown variable 'w' (declare it under \"params\")"
    );
    assert_eq!(err(r#"{"surfaces": {"g": "x", "q": "z"}, "speed": {"knots": [[0,1]]}}"#), "start: missing");
    assert_eq!(
        err(r#"{"surfaces": {"g": "x", "q": "z"}, "start": [0, 0], "speed": {"knots": [[0,1],[1,1]]}}"#),
        "start: expected [x, y, z], got [0,0]"
    );
    assert_eq!(
        err(r#"{"surfaces": {"g": "x", "q": "z"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1]]}}"#),
        "speed.knots[1]: expected 2 numbers [t, v], got [1]"
    );
    assert!(err("{").starts_with("scene: invalid JSON: "));
    assert_eq!(err("[]"), "scene: expected an object, got an array");
}

/// The field is data: `err.field()` is the path, and the text is `field: message`.
#[test]
fn errors_carry_the_field_as_data() {
    let scene = |speed: &str, extra: &str| {
        format!(
            r#"{{"surfaces": {{"g": "x^2+y^2+z^2-1", "q": "z-0.6"}}, "start": [0.8, 0, 0.6],
                "speed": {speed}{extra}}}"#
        )
    };
    let ok_speed = r#"{"knots": [[0, 1], [3, 1]]}"#;
    let cases = [
        (scene(ok_speed, r#", "fps": -1"#), "fps", "must be in (0, 1000], got -1"),
        (scene(r#"{"knots": [[0, 1], [1]]}"#, ""), "speed.knots[1]", "expected 2 numbers [t, v], got [1]"),
        (
            scene(r#"{"knots": [[0, 1], [1, 1], [0.5, 2]]}"#, ""),
            "speed.knots[2]",
            "knot times must be strictly increasing: knot 2 has t = 0.5 after knot 1 with t = 1",
        ),
        (scene(r#"{"knots": []}"#, ""), "speed.knots", "needs at least one knot"),
        (
            r#"{"surfaces": {"g": "x+sinn(x)", "q": "z"}, "start": [0,0,0], "speed": {"knots": [[0,1],[1,1]]}}"#
                .to_string(),
            "surfaces.g",
            "unknown function 'sinn' at column 3",
        ),
        (
            scene(ok_speed, r#", "arm": {"base": [0, 0, 0], "lengths": [1, -2, 0.3]}"#),
            "arm.lengths",
            "expected 3 positive numbers, got [1, -2, 0.3]",
        ),
        (
            scene(ok_speed, r#", "arm": {"base": [0, 0, 0], "lengths": [1, 1, 1], "limits": {"elbow": [90, 10]}}"#),
            "arm.limits.elbow",
            "min 90 is greater than max 10",
        ),
        (
            scene(ok_speed, r#", "arm": {"base": [0, 0, 0], "lengths": [1, 1, 1], "sotf": 0.2}"#),
            "arm",
            "unknown key 'sotf' (did you mean 'soft'?)",
        ),
        ("[]".to_string(), "scene", "expected an object, got an array"),
    ];
    for (text, field, message) in cases {
        let e = Scene::from_json_str(&text).unwrap_err();
        assert_eq!((e.field(), e.message()), (Some(field), message), "{text}");
        assert_eq!(e.to_string(), format!("{field}: {message}"));
    }
}

/// Every bad scene of tests/fixtures/bad/ that fails to parse names, as its field, the field its
/// entry in expect.json names; the text starts with that field. A knot error names the knot
/// (`speed.knots[2]` where expect.json says `speed.knots`). Entries that parse (their error comes
/// from sampling: `frame …`, `start: point …`, `speed` overflow) are skipped.
#[test]
fn bad_fixtures_name_their_field() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/bad");
    let expect: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/expect.json")).unwrap()).unwrap();
    let (mut parsed, mut failed) = (0, 0);
    for (name, want) in expect.as_object().unwrap() {
        let want = want.as_str().unwrap();
        let text = std::fs::read_to_string(format!("{dir}/{name}")).unwrap();
        let Err(e) = Scene::from_json_str(&text) else {
            parsed += 1;
            continue;
        };
        failed += 1;
        let field = e.field().unwrap_or_else(|| panic!("{name}: no field in {e}"));
        let knot = field.strip_prefix(want).is_some_and(|rest| {
            rest.strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .is_some_and(|i| i.parse::<usize>().is_ok())
        });
        assert!(field == want || (want == "speed.knots" && knot), "{name}: field {field:?}, wanted {want:?}");
        assert!(e.to_string().starts_with(want), "{name}: {e}");
    }
    assert!(failed >= 55 && parsed <= 10, "{failed} failed to parse, {parsed} parsed");
}
