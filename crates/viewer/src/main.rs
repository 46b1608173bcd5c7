//! `viewer`: the windowed debug visualiser, or a headless render to PNG.

use core::time::Duration;
use std::path::PathBuf;
use std::process::ExitCode;

use predict_core::config::PredictConfig;
use viewer::camera::Orbit;
use viewer::draw::Layers;
use viewer::live::{Body, Live, LoadedScene};

const HELP: &str = "\
viewer — a character walking over terrain with predictive foot IK, every prediction step drawn

USAGE:
    viewer [OPTIONS]

With no options: a window on the generated stairs (15 cm risers) with the generated biped.

OPTIONS:
    --scenario NAME     one of the evaluator's scenarios (predict-eval --list) [stairs_up_15cm]
    --terrain FILE      a glTF terrain (.glb/.gltf) instead, walked
    --character FILE    a BVH take or a glTF biped or quadruped (.glb/.gltf) instead of the
                        generated biped
    --unit M            metres per unit of the --character glTF (the Fox: 0.01) [1]
    --mode MODE         predictive, reactive, or both (the other one ghosted) [predictive]
    --no-debug          hide the prediction steps and reactive traces
    --no-mesh           draw the character as bones only (no skinned mesh)
    --fps N             simulation rate [60]
    --headless          render without a window (lavapipe works); prints frame time statistics
    --frames N          headless: frames to simulate and render [240]
    --screenshot PATH   headless: write the last frame as PNG
    --width W           headless: image width [1280]
    --height H          headless: image height [720]
    --quit-after S      windowed: close after S seconds (smoke tests)
    --window-shot PATH  windowed: with --quit-after, save the whole window as PNG first
    -h, --help          this text
";

struct Args {
    scenario: String,
    terrain: Option<PathBuf>,
    character: Option<PathBuf>,
    unit: Option<f32>,
    mode: String,
    debug: bool,
    mesh: bool,
    fps: u32,
    headless: bool,
    frames: u32,
    screenshot: Option<PathBuf>,
    width: u32,
    height: u32,
    quit_after: Option<f32>,
    window_shot: Option<PathBuf>,
}

fn parse() -> Result<Option<Args>, String> {
    let mut a = Args {
        scenario: "stairs_up_15cm".into(),
        terrain: None,
        character: None,
        unit: None,
        mode: "predictive".into(),
        debug: true,
        mesh: true,
        fps: 60,
        headless: false,
        frames: 240,
        screenshot: None,
        width: 1280,
        height: 720,
        quit_after: None,
        window_shot: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        fn number<T: core::str::FromStr>(name: &str, v: String) -> Result<T, String> {
            v.parse()
                .map_err(|_| format!("{name}: `{v}` is not a valid number"))
        }
        match flag.as_str() {
            "-h" | "--help" => return Ok(None),
            "--scenario" => a.scenario = value("--scenario")?,
            "--terrain" => a.terrain = Some(value("--terrain")?.into()),
            "--character" => a.character = Some(value("--character")?.into()),
            "--unit" => {
                let u: f32 = number("--unit", value("--unit")?)?;
                if !(u.is_finite() && u > 0.0) {
                    return Err(format!("--unit: {u} is not a positive length"));
                }
                a.unit = Some(u);
            }
            "--mode" => a.mode = value("--mode")?,
            "--no-debug" => a.debug = false,
            "--no-mesh" => a.mesh = false,
            "--fps" => a.fps = number("--fps", value("--fps")?)?,
            "--headless" => a.headless = true,
            "--frames" => a.frames = number("--frames", value("--frames")?)?,
            "--screenshot" => a.screenshot = Some(value("--screenshot")?.into()),
            "--width" => a.width = number("--width", value("--width")?)?,
            "--height" => a.height = number("--height", value("--height")?)?,
            "--window-shot" => a.window_shot = Some(value("--window-shot")?.into()),
            "--quit-after" => a.quit_after = Some(number("--quit-after", value("--quit-after")?)?),
            other => return Err(format!("unknown option `{other}` (see --help)")),
        }
    }
    if !matches!(a.mode.as_str(), "predictive" | "reactive" | "both") {
        return Err(format!(
            "--mode: `{}`; expected predictive, reactive or both",
            a.mode
        ));
    }
    if a.fps == 0 || a.fps > 1000 {
        return Err(format!("--fps: {} is outside 1–1000", a.fps));
    }
    if a.width == 0 || a.height == 0 || a.width > 8192 || a.height > 8192 {
        return Err(format!(
            "--width/--height: {}×{} is outside 1–8192",
            a.width, a.height
        ));
    }
    if a.window_shot.is_some() && a.quit_after.is_none() {
        return Err("--window-shot needs --quit-after".into());
    }
    if a.quit_after.is_some_and(|s| !s.is_finite() || s < 0.0) {
        return Err("--quit-after: expected a non-negative number of seconds".into());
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
    // Bad files are errors; in the window they are also shown, over the default scene.
    let mut messages = Vec::new();
    let scene = match &args.terrain {
        Some(path) => LoadedScene::gltf(path),
        None => LoadedScene::scenario(&args.scenario),
    };
    let scene = match scene {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            if args.headless {
                return ExitCode::FAILURE;
            }
            messages.push(e);
            match LoadedScene::scenario("stairs_up_15cm") {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    };
    let generated = || Body::generated();
    let body = match &args.character {
        Some(path) => match Body::load_with_unit(path, args.unit) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("error: {e}");
                if args.headless {
                    return ExitCode::FAILURE;
                }
                messages.push(e);
                generated()
            }
        },
        None => generated(),
    };
    let config = PredictConfig {
        is_apply_predict_ik: args.mode != "reactive",
        ..body.config()
    };
    let layers = Layers {
        both: args.mode == "both",
        debug: args.debug,
        mesh: args.mesh,
    };
    // The skinned mesh: the generated biped's (embedded), or a glTF biped's own in metres (a
    // quadruped, or a file in other units, is drawn as bones).
    let mesh = match &args.character {
        None => Some(viewer::skin::SkinnedMesh::generated()),
        Some(p)
            if matches!(&body, Body::Biped(c) if c.foot_count() == 2) && args.unit.is_none() =>
        {
            Some(viewer::skin::SkinnedMesh::load(p))
        }
        Some(_) => None,
    };
    let mut live = Live::new(scene, body, config, args.fps);
    match mesh {
        Some(Ok(m)) => live.mesh = Some(m),
        Some(Err(e)) => {
            eprintln!("warning: no skinned mesh: {e}");
            messages.push(format!("no skinned mesh: {e}"));
        }
        None => {}
    }
    if args.headless {
        return headless(&args, &mut live, layers);
    }
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("predictive foot IK"),
        ..eframe::NativeOptions::default()
    };
    let quit_after = args.quit_after.map(Duration::from_secs_f32);
    let window_shot = args.window_shot.clone();
    let result = eframe::run_native(
        "predictive foot IK",
        options,
        Box::new(move |cc| {
            Ok(Box::new(viewer::app::ViewerApp::new(
                cc,
                live,
                layers,
                messages,
                quit_after,
                window_shot,
            )))
        }),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!(
                "error: cannot open the window: {e}\n(no display? run under xvfb-run, or use \
                 --headless --screenshot out.png)"
            );
            ExitCode::FAILURE
        }
    }
}

fn headless(args: &Args, live: &mut Live, layers: Layers) -> ExitCode {
    let gpu = match viewer::render::Gpu::new() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let shot = match viewer::headless::render(
        &gpu,
        live,
        args.frames,
        (args.width, args.height),
        layers,
        Orbit::default(),
    ) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let (median, p95, max) = shot.stats();
    println!(
        "{} frames of {} at {}×{} on {}: median {median:.2} ms ({:.0} fps), p95 {p95:.2} ms, max {max:.2} ms",
        shot.frame_ms.len(),
        live.scene.name,
        shot.width,
        shot.height,
        gpu.adapter_name,
        1000.0 / median.max(1e-9),
    );
    if let Some(path) = &args.screenshot {
        if let Err(e) = viewer::headless::write_png(path, shot.width, shot.height, &shot.rgba) {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
        println!("wrote {}", path.display());
    }
    ExitCode::SUCCESS
}
