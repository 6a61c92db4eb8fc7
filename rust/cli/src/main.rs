//! `velocurve`: scene file in, samples (JSON or CSV), BVH or binary glTF out. Every command solves the
//! scene once ([`Scene::solve`]) and streams one of the writers of [`velocurve_core::export`] to
//! standard output (or, for glTF, a file).
//!
//! Exit codes: 0 success; 2 bad input, including a scene file that cannot be read (one line on
//! stderr naming the field); 1 the output could not be written (e.g. a closed pipe or a full
//! disk).

use std::io::{BufWriter, Read, Write};
use std::process::ExitCode;
use velocurve_core::export::{self, BvhOptions, ExportError, GltfOptions, Up};
use velocurve_core::{Mesher, Scene, Sequence};

const HELP: &str = "velocurve: velocity interpolation along implicit curves g = q = 0

USAGE:
    velocurve sample SCENE.json [--format json|csv]   both sample sequences (velocity, linear)
    velocurve bvh SCENE.json [--sequence velocity|linear] [--up z|y]
                                                      the arm's motion as BVH (default: velocity,
                                                      scene axes; --up y: (x, y, z) -> (x, z, -y))
    velocurve gltf SCENE.json [-o FILE] [--no-surfaces]
                                                      binary glTF 2.0 (.glb), y-up: both arms
                                                      animated, curve, samples, surfaces; to
                                                      standard output without -o
    velocurve fit SCENE.json [--length L]             the fastest rest-to-rest motion within the
                                                      scene's \"limits\" over arc length L (default:
                                                      one loop of a closed curve); prints the scene
                                                      with the fitted speed and duration
    velocurve validate SCENE.json                     check a scene; prints 'ok' or the error
    velocurve --help                                  this text

SCENE.json may be '-' to read the scene from standard input. The scene format is described in
the README (section \"Scene file\"). Numbers are printed at full f64 precision.

EXIT CODES:
    0  success
    1  output could not be written
    2  bad input (including an unreadable scene file): one line on stderr names the
       field and the problem";

enum Failure {
    Usage(String),
    Input(String),
    /// The output could not be written (exit code 1).
    Output(String),
    /// Standard output failed while text was written to it (a closed pipe, a full disk): exit
    /// code 1, and nothing more to say.
    Closed,
}

/// Write text to `out` with `f` and flush it; a failure is the output's ([`Failure::Closed`]).
fn print<W: Write>(out: &mut W, f: impl FnOnce(&mut W) -> std::io::Result<()>) -> Result<(), Failure> {
    f(out).and_then(|()| out.flush()).map_err(|_| Failure::Closed)
}

fn read_scene(path: &str) -> Result<String, Failure> {
    let mut text = String::new();
    let limit = velocurve_core::scene::MAX_SCENE_BYTES as u64 + 1;
    let res = if path == "-" {
        std::io::stdin().take(limit).read_to_string(&mut text)
    } else {
        std::fs::File::open(path).and_then(|f| f.take(limit).read_to_string(&mut text))
    };
    res.map_err(|e| match e.kind() {
        std::io::ErrorKind::InvalidData => Failure::Input(format!("scene: {path} is not UTF-8 text")),
        _ => Failure::Input(format!("cannot read {path}: {e}")),
    })?;
    Ok(text)
}

/// Run the command `args`, writing what it prints to `out`.
fn run(args: &[String], out: &mut impl Write) -> Result<(), Failure> {
    let cmd = args.first().map(String::as_str);
    match cmd {
        None | Some("--help") | Some("-h") | Some("help") => print(out, |o| writeln!(o, "{HELP}")),
        Some("sample") | Some("validate") | Some("bvh") | Some("fit") => {
            let mut path = None;
            let mut length = None;
            let mut format = "json".to_string();
            let mut sequence = "velocity".to_string();
            let mut up = Up::Z;
            let mut it = args[1..].iter();
            while let Some(a) = it.next() {
                match a.as_str() {
                    "--format" => {
                        format = it
                            .next()
                            .cloned()
                            .ok_or_else(|| Failure::Usage("--format needs json or csv".into()))?
                    }
                    f if f.starts_with("--format=") => format = f["--format=".len()..].to_string(),
                    "--sequence" => {
                        sequence = it
                            .next()
                            .cloned()
                            .ok_or_else(|| Failure::Usage("--sequence needs velocity or linear".into()))?
                    }
                    "--up" if cmd == Some("bvh") => {
                        let a = it.next().map(String::as_str).unwrap_or("");
                        up = Up::parse(a)
                            .ok_or_else(|| Failure::Usage(format!("--up needs z or y, got '{a}'")))?
                    }
                    "--length" if cmd == Some("fit") => {
                        let l = it.next().ok_or_else(|| Failure::Usage("--length needs a number".into()))?;
                        let x: f64 = l
                            .parse()
                            .map_err(|_| Failure::Usage(format!("--length: expected a number, got '{l}'")))?;
                        length = Some(x);
                    }
                    f if f.starts_with("--") => return Err(Failure::Usage(format!("unknown option '{f}'"))),
                    p => {
                        if path.replace(p.to_string()).is_some() {
                            return Err(Failure::Usage("give exactly one SCENE.json".into()));
                        }
                    }
                }
            }
            if format != "json" && format != "csv" {
                return Err(Failure::Usage(format!("--format: unknown format '{format}' (use json or csv)")));
            }
            let path = path.ok_or_else(|| Failure::Usage("missing SCENE.json (or '-' for stdin)".into()))?;
            let text = read_scene(&path)?;
            let scene = Scene::from_json_str(&text).map_err(|e| Failure::Input(e.to_string()))?;
            if cmd == Some("validate") {
                return print(out, |o| o.write_all(b"ok\n"));
            }
            if cmd == Some("fit") {
                let fit = scene.fit(length).map_err(|e| Failure::Input(e.to_string()))?;
                return print(out, |o| writeln!(o, "{}", fit.scene.to_json()));
            }
            let sequence = Sequence::parse(&sequence).ok_or_else(|| {
                Failure::Usage(format!("--sequence: unknown sequence '{sequence}' (use velocity or linear)"))
            })?;
            let solution = scene.solve().map_err(|e| Failure::Input(e.to_string()))?;
            if cmd == Some("bvh") {
                print(out, |o| export::bvh::write(&solution, &BvhOptions { sequence, up }, o))
            } else if format == "csv" {
                print(out, |o| export::csv::write(&solution, o))
            } else {
                print(out, |o| export::json::write(&solution, o))
            }
        }
        Some("gltf") => gltf(&args[1..], out),
        Some(other) => Err(Failure::Usage(format!("unknown command '{other}' (try velocurve --help)"))),
    }
}

/// `velocurve gltf SCENE.json [-o FILE] [--no-surfaces]`: the binary file, to FILE or `out`
/// (standard output).
fn gltf(args: &[String], out: &mut impl Write) -> Result<(), Failure> {
    let (mut path, mut file, mut options) = (None, None, GltfOptions::default());
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-o" | "--output" => {
                file =
                    Some(it.next().cloned().ok_or_else(|| Failure::Usage(format!("{a} needs a file name")))?)
            }
            "--no-surfaces" => options.surfaces = false,
            f if f.starts_with("--") || (f.starts_with('-') && f != "-") => {
                return Err(Failure::Usage(format!("unknown option '{f}'")))
            }
            p => {
                if path.replace(p.to_string()).is_some() {
                    return Err(Failure::Usage("give exactly one SCENE.json".into()));
                }
            }
        }
    }
    let path = path.ok_or_else(|| Failure::Usage("missing SCENE.json (or '-' for stdin)".into()))?;
    let scene = Scene::from_json_str(&read_scene(&path)?).map_err(|e| Failure::Input(e.to_string()))?;
    let solution = scene.solve().map_err(|e| Failure::Input(e.to_string()))?;
    let mut mesher = Mesher::default();
    match file {
        // The whole file first, so that a scene that cannot be exported leaves no file behind.
        Some(file) => {
            let bytes = export::gltf::to_bytes(&solution, &options, &mut mesher)
                .map_err(|e| Failure::Input(e.to_string()))?;
            std::fs::write(&file, &bytes).map_err(|e| Failure::Output(format!("cannot write {file}: {e}")))
        }
        None => export::gltf::write(&solution, &options, &mut mesher, out)
            .and_then(|()| out.flush().map_err(ExportError::Io))
            .map_err(|e| match e {
                ExportError::Scene(e) => Failure::Input(e.to_string()),
                ExportError::Io(e) => Failure::Output(format!("standard output: {e}")),
            }),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut out = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match run(&args, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Closed) => ExitCode::from(1),
        Err(Failure::Usage(m)) | Err(Failure::Input(m)) => {
            eprintln!("velocurve: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Output(m)) => {
            eprintln!("velocurve: {m}");
            ExitCode::from(1)
        }
    }
}
