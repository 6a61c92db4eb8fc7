//! Fuzz the expression parser and evaluator: any text either fails with an error that has a
//! message, or compiles to a tape that evaluates (value, gradient, Hessian) without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;
use velocurve_core::Expr;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match Expr::parse(text, &[("r", 1.5), ("a", -0.25)]) {
        Ok(e) => {
            let p = [0.3, -0.7, 1.1];
            let _ = e.eval(p, &mut Vec::new());
            let _ = e.eval_jet1(p, &mut Vec::new());
            let _ = e.eval_jet2(p, &mut Vec::new());
        }
        Err(err) => assert!(!err.message.is_empty()),
    }
});
