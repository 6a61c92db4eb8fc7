//! What the CLI test files share: running the `velocurve` binary.

use std::io::Write;
use std::process::{Command, Output, Stdio};

/// Run `velocurve` with `args`, writing `stdin` (if any) to its standard input. A command that
/// exits before reading its input (a usage error, a bad option) closes the pipe: the write may
/// then fail with a broken pipe, which is no failure of the test (its exit code and stderr are
/// what the tests check).
pub fn run(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_velocurve"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn velocurve");
    let mut pipe = child.stdin.take().unwrap();
    if let Some(text) = stdin {
        if let Err(e) = pipe.write_all(text.as_bytes()) {
            assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "writing the input: {e}");
        }
    }
    drop(pipe);
    child.wait_with_output().unwrap()
}
