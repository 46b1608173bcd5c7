//! `curve-bake`: the command line. Argument parsing and error reports only; the work is in the
//! library.

use std::path::PathBuf;
use std::process::ExitCode;

use curve_bake::{BakeError, BakeOptions, BoneMap, FileBake, bake_file, write_clip};

const HELP: &str = r#"curve-bake: bake locomotion takes into predict-core clip assets

USAGE:
    curve-bake inspect FILE...                  joints, length and detected phases
    curve-bake bake FILE... --out DIR           write DIR/<name>.clip.json for each take or
                                                glTF animation
    curve-bake bake FILE.bvh... --layout        write the SPEC §2.3 layout beside each clip's
                                                folder: <4th>_<2nd>_<1st>Curves/<1st>_<Dir>/
    curve-bake bind --map MAP.json --character TYPE --state STATE --gait walk|run --curves DIR
                                                set one record of a character file (SPEC §2.4)
    curve-bake help                             this help

OPTIONS (bake):
    --out DIR     output folder (created if missing)
    --force       replace existing outputs
    --unit M      metres per file unit (default: 0.01 for BVH, 1 for glTF)
    --layout      write into the seed's folder layout instead of --out
    --binary      write the compact binary format (<name>.clip.bin) instead of JSON

OPTIONS (bake, inspect):
    --clip NAME   only this glTF animation (repeatable); default: every animation with a gait
    --bones FILE  joint mapping (JSON) instead of detection:
                  {"pelvis": "Hips", "feet": [{"hip": "UpperLegL", "knee": "LowerLegL",
                   "ankle": "FootL", "toe": null}, {...right...}]}
    --rate HZ     samples per second for glTF animations (default 60)
    --phases FILE explicit foot phases (SPEC §2.1, rules a and c) per clip name ("*": all),
                  used instead of detection; a warning where detection disagrees by more
                  than 0.08 s: {"Walk_F": {"swing_fraction": 0.5,
                   "lift": {"fractions": [0.0, 0.5]}}}

FILE is a BVH take (.bvh) or a glTF file (.glb/.gltf): every animation of its first skin.
Joints are detected by common naming (Foot_L, mixamorig:LeftFoot, FootL, leg_joint_L_3,
b_LeftFoot01_…); a skeleton without toe joints gets a point 0.35 shin ahead of the ankle;
a quadruped (its hands reach the ground) gets four feet: hind left, hind right, front left,
front right. Phases are detected from the motion: in a take, a foot is planted while its heel
or toe is within 5 cm of its lowest height and slower than 0.7 m/s; in an in-place loop (the
root stays put and the stance feet slide back; baked as looping, its root velocity the speed
of that slide), from touch-down within 2 cm of the lowest height for as long as the foot keeps
sliding back. Thresholds are for a human leg and scale with the character's. Files are baked in parallel; each output is written atomically and an
existing one is kept unless --force is given.
"#;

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
    let mut binary = false;
    let mut bind = std::collections::BTreeMap::new();
    let mut options = BakeOptions::default();
    let mut only: Vec<String> = Vec::new();
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(it.next().ok_or("--out needs a folder")?.into()),
            "--force" => force = true,
            "--layout" => layout = true,
            "--binary" => binary = true,
            k @ ("--map" | "--character" | "--state" | "--gait" | "--curves") => {
                let v = it.next().ok_or(format!("{k} needs a value"))?;
                bind.insert(k.trim_start_matches("--").to_string(), v.clone());
            }
            "--clip" => only.push(it.next().ok_or("--clip needs an animation name")?.clone()),
            "--bones" => {
                let f = PathBuf::from(it.next().ok_or("--bones needs a file")?);
                options.mapping = Some(BoneMap::read_mapping(&f).map_err(|e| e.to_string())?);
            }
            "--phases" => {
                let f = PathBuf::from(it.next().ok_or("--phases needs a file")?);
                options.phases = curve_bake::read_phases(&f).map_err(|e| e.to_string())?;
            }
            "--rate" => {
                let v = it.next().ok_or("--rate needs a number")?;
                options.sample_rate = v
                    .parse()
                    .ok()
                    .filter(|u: &f32| u.is_finite() && *u >= 1.0 && *u <= 1000.0)
                    .ok_or(format!("--rate: `{v}` is not between 1 and 1000"))?;
            }
            "--unit" => {
                let v = it.next().ok_or("--unit needs a number")?;
                options.unit = Some(
                    v.parse()
                        .ok()
                        .filter(|u: &f32| u.is_finite() && *u > 0.0)
                        .ok_or(format!("--unit: `{v}` is not a positive number"))?,
                );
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
                let file = bake_file(f, &options, &only).map_err(|e| e.to_string())?;
                for b in &file.baked {
                    print_inspection(f, b);
                    for w in &b.warnings {
                        eprintln!("warning: {}: {w}", f.display());
                    }
                }
                for (name, e) in &file.skipped {
                    println!("{}: animation {name} skipped: {e}", f.display());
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
            type Outcome = Result<(Vec<PathBuf>, FileBake), BakeError>;
            let done = core::sync::atomic::AtomicUsize::new(0);
            let results: Vec<Outcome> = std::thread::scope(|scope| {
                let handles: Vec<_> = files
                    .iter()
                    .map(|f| {
                        let out = &out;
                        let (options, only, done) = (&options, &only, &done);
                        let total = files.len();
                        scope.spawn(move || -> Result<(Vec<PathBuf>, FileBake), BakeError> {
                            // Progress as each file finishes (they bake in parallel).
                            let report = |what: &str| {
                                let k = done.fetch_add(1, core::sync::atomic::Ordering::Relaxed);
                                eprintln!("[{}/{total}] {}: {what}", k + 1, f.display());
                            };
                            let outcome = (|| {
                                let mut file = bake_file(f, options, only)?;
                                let mut written = Vec::new();
                                for baked in &file.baked {
                                    let dir = if layout {
                                        let d = curve_bake::layout::direction_folder(
                                            f,
                                            baked.clip.direction,
                                        )?;
                                        std::fs::create_dir_all(&d).map_err(|source| {
                                            BakeError::Io {
                                                path: d.clone(),
                                                source,
                                            }
                                        })?;
                                        d
                                    } else {
                                        out.clone()
                                    };
                                    let name = baked.clip.name.replace(['/', '\\'], "_");
                                    let ext = if binary { "bin" } else { "json" };
                                    let target = dir.join(format!("{name}.clip.{ext}"));
                                    write_clip(&baked.clip, &target, force)?;
                                    written.push(target);
                                }
                                file.baked.clear();
                                Ok((written, file))
                            })();
                            match &outcome {
                                Ok((w, _)) => report(&format!("{} clips", w.len())),
                                Err(_) => report("failed"),
                            }
                            outcome
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().expect("bake thread"))
                    .collect()
            });
            let mut failed = 0;
            for r in &results {
                match r {
                    Ok((paths, file)) => {
                        for p in paths {
                            eprintln!("wrote {}", p.display());
                        }
                        for (name, e) in &file.skipped {
                            eprintln!("skipped animation {name}: {e}");
                        }
                    }
                    Err(e) => {
                        eprintln!("error: {e}");
                        failed += 1;
                    }
                }
            }
            if failed > 0 {
                Err(format!("{failed} of {} files failed", results.len()))
            } else {
                Ok(())
            }
        }
        other => Err(format!("unknown command `{other}` (see curve-bake help)")),
    }
}

fn print_inspection(f: &std::path::Path, b: &curve_bake::Baked) {
    println!(
        "{}: {} joints, clip {}, {:.3} s{}, gait {:?}, direction {}",
        f.display(),
        b.joints.len(),
        b.clip.name,
        b.clip.length(),
        if b.clip.phases.is_looping() {
            " (loop)"
        } else {
            ""
        },
        b.clip.gait,
        b.clip.direction
    );
    println!(
        "  root velocity (root space) {:.2} m/s",
        b.clip.root_velocity
    );
    let whole = b.clip.root_motion(0.0, b.clip.length());
    let heights = b.clip.root_motion.height.keys();
    let (low, high) = heights
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), k| {
            (l.min(k.value), h.max(k.value))
        });
    println!(
        "  root motion: {:.2} m along [{:.2}, {:.2}], turning {:.0}°{}; root height {:.2}-{:.2} m",
        whole.translation.length(),
        whole.translation.x,
        whole.translation.z,
        whole.turn.to_degrees(),
        if b.clip.phases.is_looping() {
            " (an in-place loop: its stance feet's slide)"
        } else {
            ""
        },
        low,
        high
    );
    let names = ["left", "right", "front left", "front right"];
    for (foot, swings) in b.report.swings.iter().enumerate() {
        let side = names.get(foot).copied().unwrap_or("other");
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
