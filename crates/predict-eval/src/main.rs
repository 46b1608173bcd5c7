//! `predict-eval`: runs every scenario with reactive and predictive foot IK and prints the
//! motion-quality metrics. `predict-eval --help` lists the options.

use std::path::PathBuf;
use std::process::ExitCode;

use predict_eval::metrics::{Metrics, measure};
use predict_eval::scenes::{self, Scene};
use predict_eval::sim::{Character, Mode, Schedule, Take, TakePrediction, simulate, simulate_take};

const HELP: &str = "\
predict-eval: predictive versus reactive foot IK on generated scenarios

USAGE:
    predict-eval [OPTIONS]

OPTIONS:
    --scenario NAME     run only this scenario (repeatable; substring match); default: all
    --fps LIST          frame rates, comma-separated (default: 30,60,144)
    --duration SECONDS  simulated time per run (default: what keeps the character on the path)
    --json PATH         also write every run as one JSON document
    --trace PATH        also write every run's frames as CSV: per foot and frame its animated
                        and solved ankle, swing state, foot box gap to the ground (negative:
                        penetration), predicted landing, root and pelvis heights
    --markdown          print the table as Markdown (as in BENCHMARKS.md): a row per scene
                        and rate, each metric as predictive / reactive
    --take FILE.bvh     play this motion-capture take (baked on the fly) instead of the
                        generated biped (repeatable); each take plays once over each scene by
                        its own root motion, placed so that it crosses the scene's obstacle
                        (default scenes: flat, stairs up/down 15 cm, stairs up 18 cm, slopes
                        up/down 20°, bumps, a 20 cm box): reactive IK, prediction from the
                        take's root motion, prediction from the velocity, and the raw take
    --character PATH    a glTF biped or quadruped (.glb/.gltf) instead of the generated one,
                        its walk and run animations baked on the fly (see curve-bake), or a
                        folder of baked clips (curve-bake bake --out DIR); over every scene
                        (directional schedules only with clips in all six directions)
    --unit M            metres per unit of the --character file (default 1)
    --terrain FILE.glb  also run on this glTF terrain (repeatable; then only these unless
                        --scenario is given); the character walks along +Z from the origin
    --plot DIR          also write DIR/<scenario>_<fps>hz.png: pelvis and sole heights over
                        time, reactive (warm colours) against predictive (cool), ground grey
    --write-assets DIR  write every scene as DIR/<name>.glb and exit (the committed
                        assets/terrain/ files are exactly this output)
    --write-character FILE.glb
                        write the generated biped as a skinned glTF with its idle, walk and
                        run clips (six directions) and exit (assets/character/ holds it)
    --list              list the scenarios and exit
    -h, --help          this help
";

struct Args {
    scenarios: Vec<String>,
    fps: Vec<u32>,
    duration: Option<f32>,
    json: Option<PathBuf>,
    trace: Option<PathBuf>,
    list: bool,
    markdown: bool,
    takes: Vec<PathBuf>,
    character: Option<PathBuf>,
    unit: Option<f32>,
    write_character: Option<PathBuf>,
    write_assets: Option<PathBuf>,
    terrains: Vec<PathBuf>,
    plot: Option<PathBuf>,
}

fn parse() -> Result<Option<Args>, String> {
    let mut a = Args {
        scenarios: Vec::new(),
        fps: vec![30, 60, 144],
        duration: None,
        json: None,
        trace: None,
        list: false,
        markdown: false,
        takes: Vec::new(),
        character: None,
        unit: None,
        write_character: None,
        write_assets: None,
        terrains: Vec::new(),
        plot: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .ok_or_else(|| format!("{name} needs a value (see --help)"))
        };
        match arg.as_str() {
            "-h" | "--help" => return Ok(None),
            "--scenario" => a.scenarios.push(value("--scenario")?),
            "--fps" => {
                a.fps = value("--fps")?
                    .split(',')
                    .map(|s| {
                        s.trim()
                            .parse::<u32>()
                            .ok()
                            .filter(|&f| f > 0)
                            .ok_or_else(|| format!("--fps: `{s}` is not a positive integer"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--duration" => {
                let v = value("--duration")?;
                a.duration = Some(
                    v.parse::<f32>()
                        .ok()
                        .filter(|d| d.is_finite() && *d > 0.0)
                        .ok_or_else(|| {
                            format!("--duration: `{v}` is not a positive number of seconds")
                        })?,
                );
            }
            "--json" => a.json = Some(PathBuf::from(value("--json")?)),
            "--trace" => a.trace = Some(PathBuf::from(value("--trace")?)),
            "--list" => a.list = true,
            "--markdown" => a.markdown = true,
            "--take" => a.takes.push(PathBuf::from(value("--take")?)),
            "--write-character" => {
                a.write_character = Some(PathBuf::from(value("--write-character")?));
            }
            "--character" => a.character = Some(PathBuf::from(value("--character")?)),
            "--unit" => {
                let v = value("--unit")?;
                a.unit = Some(
                    v.parse()
                        .ok()
                        .filter(|u: &f32| u.is_finite() && *u > 0.0)
                        .ok_or(format!("--unit: `{v}` is not a positive number"))?,
                );
            }
            "--plot" => a.plot = Some(PathBuf::from(value("--plot")?)),
            "--terrain" => a.terrains.push(PathBuf::from(value("--terrain")?)),
            "--write-assets" => a.write_assets = Some(PathBuf::from(value("--write-assets")?)),
            other => return Err(format!("unknown argument `{other}` (see --help)")),
        }
    }
    Ok(Some(a))
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(Some(a)) => a,
        Ok(None) => {
            print!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut all = predict_eval::scenarios();
    for path in &args.terrains {
        match predict_core::terrain::gltf_triangles(path) {
            Ok((vertices, triangles)) => {
                let name = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |s| s.to_string_lossy().to_string(),
                );
                all.push((
                    Scene {
                        name,
                        vertices,
                        triangles,
                    },
                    Schedule::Walk,
                ));
            }
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let mut args = args;
    if !args.terrains.is_empty() && args.scenarios.is_empty() {
        args.scenarios = all[all.len() - args.terrains.len()..]
            .iter()
            .map(|(s, _)| s.name.clone())
            .collect();
    }
    if args.list {
        for (s, sch) in &all {
            println!("{} ({})", s.name, sch.name());
        }
        return ExitCode::SUCCESS;
    }
    if let Some(path) = &args.write_character {
        return match predict_eval::character_glb::write_character(path) {
            Ok(()) => {
                eprintln!("wrote {}", path.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    if let Some(dir) = &args.write_assets {
        return match predict_eval::export::write_scenes(&scenes::all(), dir) {
            Ok(paths) => {
                for p in paths {
                    eprintln!("wrote {}", p.display());
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    if !args.takes.is_empty() {
        return run_takes(&args, &all);
    }
    let chosen: Vec<_> = all
        .iter()
        .filter(|(s, _)| {
            args.scenarios.is_empty() || args.scenarios.iter().any(|n| s.name.contains(n.as_str()))
        })
        .collect();
    if chosen.is_empty() {
        eprintln!(
            "error: no scenario matches {:?} (see --list)",
            args.scenarios
        );
        return ExitCode::from(2);
    }
    let character = match &args.character {
        Some(path) => match if path.is_dir() {
            Character::from_baked_folder(path)
        } else {
            Character::from_gltf(path, args.unit)
        } {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        },
        None => Character::generated(),
    };
    let config = character.config();
    let mut runs = Vec::new();
    let mut trace = String::new();
    if args.markdown {
        print_markdown_header(&["scenario"]);
    } else {
        println!(
            "{:<32} {:>4} {:<10} {:>8} {:>7} {:>6} {:>8} {:>8} {:>7} {:>9} {:>8} {:>8} {:>5}",
            "scenario",
            "fps",
            "mode",
            "pen_max",
            "pen>5%",
            "coll",
            "clear_cm",
            "float_mm",
            "skate",
            "jerk_rms",
            "land_p95",
            "lead_ms",
            "reach"
        );
    }
    for (i, (scene, schedule)) in chosen.iter().enumerate() {
        eprintln!("[{}/{}] {}", i + 1, chosen.len(), scene.name);
        if let Err(missing) = character.supports(*schedule) {
            eprintln!("  skipped: {missing}");
            continue;
        }
        let Some(terrain) = scene_terrain(scene) else {
            return ExitCode::FAILURE;
        };
        for &fps in &args.fps {
            let mut pair = Vec::new();
            let mut rows = Vec::new();
            for mode in [Mode::Reactive, Mode::Predictive] {
                let run = match simulate(
                    &terrain,
                    &character,
                    *schedule,
                    mode,
                    fps,
                    args.duration.unwrap_or(schedule.duration()),
                    &config,
                ) {
                    Ok(r) => r,
                    Err(e) => {
                        eprintln!("error: scenario {} at {fps} Hz: {e}", scene.name);
                        return ExitCode::FAILURE;
                    }
                };
                let m = measure(&run, &terrain, &config);
                if !args.markdown {
                    print_row(&scene.name, fps, mode.name(), &m);
                }
                runs.push(run_json(&scene.name, &character.name, mode, fps, &m, &run));
                if args.trace.is_some() {
                    trace.push_str(&predict_eval::trace::rows(
                        &scene.name,
                        &character.name,
                        mode.name(),
                        &run,
                        &terrain,
                        &config,
                    ));
                }
                rows.push((m, run.prediction_queries + run.reactive_traces));
                pair.push(run);
            }
            if args.markdown {
                print_markdown_pair(&[&scene.name], fps, &rows[1], &rows[0]);
            }
            if let Some(dir) = &args.plot {
                let path = dir.join(format!("{}_{fps}hz.png", scene.name));
                if let Err(e) = write_plot(dir, &path, &terrain, &pair) {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    }
    finish(&args, runs, &trace)
}

/// A scene's terrain, or `None` after reporting why it is refused.
fn scene_terrain(scene: &Scene) -> Option<predict_core::terrain::TriangleTerrain> {
    scene
        .terrain()
        .map_err(|e| eprintln!("error: scenario {}: {e}", scene.name))
        .ok()
}

/// Writes the JSON document and the trace when asked for; the exit code of the whole run.
fn finish(args: &Args, runs: Vec<serde_json::Value>, trace: &str) -> ExitCode {
    if let Some(path) = &args.trace {
        let tmp = path.with_extension("csv.tmp");
        let text = format!("{}{trace}", predict_eval::trace::HEADER);
        if let Err(e) = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path)) {
            let _ = std::fs::remove_file(&tmp);
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.json
        && let Err(e) = write_json(path, runs)
    {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

/// One run as the JSON document (`--json`) has it: its metrics and the query counts.
fn run_json(
    scenario: &str,
    character: &str,
    mode: Mode,
    fps: u32,
    m: &Metrics,
    run: &predict_eval::sim::Run,
) -> serde_json::Value {
    serde_json::json!({
        "scenario": scenario,
        "character": character,
        "mode": mode.name(),
        "fps": fps,
        "frames": m.frames,
        "penetration_max_mm": m.penetration_max_mm,
        "penetration_frames_over_5mm_pct": m.penetration_frames_over_5mm_pct,
        "swing_collision_frames": m.swing_collision_frames,
        "min_swing_clearance_cm": m.min_swing_clearance_cm,
        "stance_float_max_mm": m.stance_float_max_mm,
        "skating_ratio": m.skating_ratio,
        "pelvis_jerk_rms": m.pelvis_jerk_rms,
        "landing_error_cm_p95": m.landing_error_cm_p95,
        "reaction_lead_ms": m.reaction_lead_ms,
        "over_reach_frames": m.over_reach_frames,
        "penetration_stance_max_mm": m.penetration_stance_max_mm,
        "penetration_swing_max_mm": m.penetration_swing_max_mm,
        "prediction_queries": run.prediction_queries,
        "reactive_traces": run.reactive_traces,
    })
}

/// Writes `{"runs": [...]}` atomically (temporary file, then rename).
fn write_json(path: &std::path::Path, runs: Vec<serde_json::Value>) -> Result<(), String> {
    let doc = serde_json::json!({ "runs": runs });
    let text = serde_json::to_string_pretty(&doc).expect("JSON of plain numbers");
    let tmp = path.with_extension("json.tmp");
    if let Err(e) = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path)) {
        let _ = std::fs::remove_file(&tmp);
        return Err(format!("cannot write {}: {e}", path.display()));
    }
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// The reactive and predictive runs of one scene as a PNG in `dir`.
fn write_plot(
    dir: &std::path::Path,
    path: &std::path::Path,
    terrain: &predict_core::terrain::TriangleTerrain,
    pair: &[predict_eval::sim::Run],
) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))
        .and_then(|()| predict_eval::plot::write_plot(path, terrain, &pair[0], &pair[1]))
}

fn print_row(name: &str, fps: u32, mode: &str, m: &Metrics) {
    let opt = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.2}"));
    println!(
        "{:<32} {:>4} {:<10} {:>8.1} {:>7.2} {:>6} {:>8.2} {:>8.1} {:>7.3} {:>9.2} {:>8} {:>8} {:>5}",
        name,
        fps,
        mode,
        m.penetration_max_mm,
        m.penetration_frames_over_5mm_pct,
        m.swing_collision_frames,
        m.min_swing_clearance_cm,
        m.stance_float_max_mm,
        m.skating_ratio,
        m.pelvis_jerk_rms,
        opt(m.landing_error_cm_p95),
        opt(m.reaction_lead_ms),
        m.over_reach_frames
    );
}

/// The Markdown table's header: the `keys` columns, then each metric as "predictive / reactive".
fn print_markdown_header(keys: &[&str]) {
    print_markdown_header_with(keys, &[]);
}

/// [`print_markdown_header`] with `extra` columns after the metrics.
fn print_markdown_header_with(keys: &[&str], extra: &[&str]) {
    const METRICS: [&str; 11] = [
        "pen. max mm",
        "pen. >5 mm %",
        "swing coll. frames",
        "min swing clear. cm",
        "stance float max mm",
        "skating",
        "pelvis jerk RMS m/s³",
        "landing err. p95 cm",
        "reaction lead ms",
        "over-reach frames",
        "terrain queries",
    ];
    let mut columns = METRICS.to_vec();
    columns.extend_from_slice(extra);
    println!("| {} | fps | {} |", keys.join(" | "), columns.join(" | "));
    println!("|{}", "---|".repeat(keys.len() + 1 + columns.len()));
}

/// One Markdown row: `keys`, the rate, then each metric as "predictive / reactive" (the
/// landing error is the prediction's alone).
fn print_markdown_pair(keys: &[&str], fps: u32, p: &(Metrics, u64), r: &(Metrics, u64)) {
    print_markdown_pair_with(keys, fps, p, r, &[]);
}

/// [`print_markdown_pair`] with `extra` cells after the metrics.
fn print_markdown_pair_with(
    keys: &[&str],
    fps: u32,
    (p, p_queries): &(Metrics, u64),
    (r, r_queries): &(Metrics, u64),
    extra: &[String],
) {
    let opt = |v: Option<f64>, d: usize| v.map_or_else(|| "–".to_string(), |x| format!("{x:.d$}"));
    let cells = [
        format!("{:.1} / {:.1}", p.penetration_max_mm, r.penetration_max_mm),
        format!(
            "{:.2} / {:.2}",
            p.penetration_frames_over_5mm_pct, r.penetration_frames_over_5mm_pct
        ),
        format!(
            "{} / {}",
            p.swing_collision_frames, r.swing_collision_frames
        ),
        format!(
            "{:.2} / {:.2}",
            p.min_swing_clearance_cm, r.min_swing_clearance_cm
        ),
        format!(
            "{:.1} / {:.1}",
            p.stance_float_max_mm, r.stance_float_max_mm
        ),
        format!("{:.3} / {:.3}", p.skating_ratio, r.skating_ratio),
        format!("{:.1} / {:.1}", p.pelvis_jerk_rms, r.pelvis_jerk_rms),
        opt(p.landing_error_cm_p95, 2),
        format!(
            "{} / {}",
            opt(p.reaction_lead_ms, 0),
            opt(r.reaction_lead_ms, 0)
        ),
        format!("{} / {}", p.over_reach_frames, r.over_reach_frames),
        format!("{p_queries} / {r_queries}"),
    ];
    let mut cells = cells.to_vec();
    cells.extend_from_slice(extra);
    println!("| {} | {fps} | {} |", keys.join(" | "), cells.join(" | "));
}

/// The real-data mode: every `--take` over the chosen (or default) scenes: reactive IK,
/// prediction from the take's root motion, prediction from the velocity, and the raw take.
fn run_takes(args: &Args, all: &[(Scene, Schedule)]) -> ExitCode {
    const DEFAULT: [&str; 8] = [
        "flat",
        "stairs_up_15cm",
        "stairs_down_15cm",
        "stairs_up_18cm",
        "slope_up_20deg",
        "slope_down_20deg",
        "bumps_5cm_60cm_seed2",
        "box_20cm_at_337cm",
    ];
    let scenes: Vec<&Scene> = all
        .iter()
        .map(|(s, _)| s)
        .filter(|s| {
            if args.scenarios.is_empty() {
                DEFAULT.contains(&s.name.as_str())
            } else {
                args.scenarios.iter().any(|n| s.name.contains(n.as_str()))
            }
        })
        .collect();
    let mut runs = Vec::new();
    let mut trace = String::new();
    if args.markdown {
        print_markdown_header_with(
            &["take", "scenario"],
            &[
                "landing err. p95 cm, velocity prediction",
                "raw skating",
                "raw stance float max mm",
            ],
        );
    }
    for path in &args.takes {
        let take = match Take::from_bvh(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        let config = take.config();
        for scene in &scenes {
            let Some(terrain) = scene_terrain(scene) else {
                return ExitCode::FAILURE;
            };
            for &fps in &args.fps {
                let mut pair = Vec::new();
                let mut rows = Vec::new();
                for (mode, prediction, label) in [
                    (Mode::Reactive, TakePrediction::RootMotion, "reactive"),
                    (Mode::Predictive, TakePrediction::RootMotion, "predictive"),
                    (
                        Mode::Predictive,
                        TakePrediction::Velocity,
                        "predictive_velocity",
                    ),
                    (Mode::Raw, TakePrediction::RootMotion, "raw"),
                ] {
                    let run = match simulate_take(&terrain, &take, mode, prediction, fps, &config) {
                        Ok(r) => r,
                        Err(e) => {
                            eprintln!("error: take {} on {}: {e}", take.name, scene.name);
                            return ExitCode::FAILURE;
                        }
                    };
                    let m = measure(&run, &terrain, &config);
                    if !args.markdown {
                        print!("{:<24} ", take.name);
                        print_row(&scene.name, fps, label, &m);
                    }
                    if args.trace.is_some() {
                        trace.push_str(&predict_eval::trace::rows(
                            &scene.name,
                            &take.name,
                            label,
                            &run,
                            &terrain,
                            &config,
                        ));
                    }
                    let mut json = run_json(&scene.name, &take.name, mode, fps, &m, &run);
                    json["mode"] = label.into();
                    runs.push(json);
                    rows.push((m, run.prediction_queries + run.reactive_traces));
                    if label == "reactive" || label == "predictive" {
                        pair.push(run);
                    }
                }
                if args.markdown {
                    let (velocity, raw) = (&rows[2].0, &rows[3].0);
                    let opt = |v: Option<f64>| v.map_or_else(|| "–".into(), |x| format!("{x:.2}"));
                    print_markdown_pair_with(
                        &[&take.name, &scene.name],
                        fps,
                        &rows[1],
                        &rows[0],
                        &[
                            opt(velocity.landing_error_cm_p95),
                            format!("{:.3}", raw.skating_ratio),
                            format!("{:.1}", raw.stance_float_max_mm),
                        ],
                    );
                }
                if let Some(dir) = &args.plot {
                    let path = dir.join(format!("{}_{}_{fps}hz.png", take.name, scene.name));
                    if let Err(e) = write_plot(dir, &path, &terrain, &pair) {
                        eprintln!("error: {e}");
                        return ExitCode::FAILURE;
                    }
                }
            }
        }
    }
    finish(args, runs, &trace)
}
