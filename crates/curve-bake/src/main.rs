//! `curve-bake`: the command line. Argument parsing and error reports only; the work is in the
//! library.

use std::path::PathBuf;
use std::process::ExitCode;

use curve_bake::{BakeError, BakeOptions, bake_bvh, write_clip};

const HELP: &str = "\
curve-bake: bake locomotion takes into predict-core clip assets

USAGE:
    curve-bake inspect FILE.bvh...              joints, length and detected phases
    curve-bake bake FILE.bvh... --out DIR       write DIR/<name>.clip.json for each take
    curve-bake bake FILE.bvh... --layout        write the SPEC §2.3 layout beside each clip's
                                                folder: <4th>_<2nd>_<1st>Curves/<1st>_<Dir>/
    curve-bake bind --map MAP.json --character TYPE --state STATE --gait walk|run --curves DIR
                                                set one record of a character file (SPEC §2.4)
    curve-bake help                             this help

OPTIONS (bake):
    --out DIR     output folder (created if missing)
    --force       replace existing outputs
    --unit M      metres per file unit (default 0.01: centimetres)
    --layout      write into the seed's folder layout instead of --out

Phases are detected from the motion: a foot is planted while its heel or toe is within 5 cm
of its lowest height and slower than 0.7 m/s. Takes are baked in parallel; each output is
written atomically and an existing one is kept unless --force is given.
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let Some(command) = args.first() else {
        print!("{HELP}");
        return Err("no command given".into());
    };
    let mut files = Vec::new();
    let mut out: Option<PathBuf> = None;
    let mut force = false;
    let mut layout = false;
    let mut bind = std::collections::BTreeMap::new();
    let mut options = BakeOptions::default();
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(it.next().ok_or("--out needs a folder")?.into()),
            "--force" => force = true,
            "--layout" => layout = true,
            k @ ("--map" | "--character" | "--state" | "--gait" | "--curves") => {
                let v = it.next().ok_or(format!("{k} needs a value"))?;
                bind.insert(k.trim_start_matches("--").to_string(), v.clone());
            }
            "--unit" => {
                let v = it.next().ok_or("--unit needs a number")?;
                options.unit = v
                    .parse()
                    .ok()
                    .filter(|u: &f32| u.is_finite() && *u > 0.0)
                    .ok_or(format!("--unit: `{v}` is not a positive number"))?;
            }
            "-h" | "--help" => {
                print!("{HELP}");
                return Ok(());
            }
            f if f.starts_with("--") => {
                return Err(format!("unknown option `{f}` (see curve-bake help)"));
            }
            f => files.push(PathBuf::from(f)),
        }
    }
    match command.as_str() {
        "help" | "-h" | "--help" => {
            print!("{HELP}");
            Ok(())
        }
        "inspect" => {
            if files.is_empty() {
                return Err("inspect needs at least one file".into());
            }
            for f in &files {
                let b = bake_bvh(f, &options).map_err(|e| e.to_string())?;
                println!(
                    "{}: {} joints, {:.3} s, gait {:?}, direction {}",
                    f.display(),
                    b.joints.len(),
                    b.clip.length(),
                    b.clip.gait,
                    b.clip.direction
                );
                println!(
                    "  root velocity (root space) {:.2} m/s",
                    b.clip.root_velocity
                );
                for (foot, swings) in b.report.swings.iter().enumerate() {
                    let side = if foot == 0 { "left" } else { "right" };
                    println!("  {side} foot: {} swings", swings.len());
                    println!("    {:>8} {:>8} {:>8}", "lift s", "land s", "swing s");
                    for s in swings {
                        println!(
                            "    {:>8.3} {:>8.3} {:>8.3}",
                            s.lift_off,
                            s.landing,
                            s.landing - s.lift_off
                        );
                    }
                }
            }
            Ok(())
        }
        "bind" => {
            let get = |k: &str| bind.get(k).cloned().ok_or(format!("bind needs --{k}"));
            let request = curve_bake::layout::BindRequest {
                map: get("map")?.into(),
                character: get("character")?,
                state: get("state")?,
                gait: get("gait")?,
                curves: get("curves")?.into(),
            };
            let file = curve_bake::layout::bind(&request).map_err(|e| e.to_string())?;
            eprintln!(
                "set {}.{} in {}",
                request.state,
                request.gait,
                file.display()
            );
            Ok(())
        }
        "bake" => {
            let out = match (out, layout) {
                (Some(o), false) => o,
                (None, true) => PathBuf::new(),
                (Some(_), true) => return Err("give either --out or --layout, not both".into()),
                (None, false) => return Err("bake needs --out DIR or --layout".into()),
            };
            if files.is_empty() {
                return Err("bake needs at least one file".into());
            }
            if !layout {
                std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            }
            let results: Vec<Result<PathBuf, BakeError>> = std::thread::scope(|scope| {
                let handles: Vec<_> = files
                    .iter()
                    .map(|f| {
                        let out = &out;
                        scope.spawn(move || {
                            let baked = bake_bvh(f, &options)?;
                            let dir = if layout {
                                let d =
                                    curve_bake::layout::direction_folder(f, baked.clip.direction)?;
                                std::fs::create_dir_all(&d).map_err(|source| BakeError::Io {
                                    path: d.clone(),
                                    source,
                                })?;
                                d
                            } else {
                                out.clone()
                            };
                            let target = dir.join(format!("{}.clip.json", baked.clip.name));
                            write_clip(&baked.clip, &target, force)?;
                            Ok(target)
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().expect("bake thread"))
                    .collect()
            });
            let mut failed = 0;
            for (i, r) in results.iter().enumerate() {
                match r {
                    Ok(p) => eprintln!("[{}/{}] wrote {}", i + 1, results.len(), p.display()),
                    Err(e) => {
                        eprintln!("[{}/{}] error: {e}", i + 1, results.len());
                        failed += 1;
                    }
                }
            }
            if failed > 0 {
                Err(format!("{failed} of {} takes failed", results.len()))
            } else {
                Ok(())
            }
        }
        other => Err(format!("unknown command `{other}` (see curve-bake help)")),
    }
}
