//! Every input committed for the fuzz targets (`fuzz/corpus/<target>/`, the seeds, and
//! `fuzz/regressions/<target>/`, each crash or hang found and then fixed) fed to the same
//! functions on stable Rust: no panic, and every property of the target held
//! (`predict_tests::fuzzing`).
use std::path::{Path, PathBuf};

use predict_tests::counting::{CountingAllocator, allocations};
use predict_tests::fuzzing::{TARGETS, run};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn inputs(kind: &str, target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz")
        .join(kind)
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut v: Vec<PathBuf> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

#[test]
fn every_corpus_and_regression_input_holds() {
    let mut total = 0;
    for target in TARGETS {
        let corpus = inputs("corpus", target);
        assert!(!corpus.is_empty(), "fuzz/corpus/{target} has no seeds");
        for path in corpus.iter().chain(&inputs("regressions", target)) {
            let data = std::fs::read(path).unwrap();
            let at = path.display().to_string();
            let outcome = std::panic::catch_unwind(|| run(target, &data, allocations));
            assert!(outcome.is_ok(), "{target}: {at} broke a property");
            total += 1;
        }
    }
    assert!(total >= TARGETS.len());
}

/// The seeds committed under `fuzz/corpus/<target>/seed-*` are what
/// `predict_tests::fuzzing::seeds` generates (`FUZZ_SEEDS_WRITE=1` writes them).
#[test]
fn the_committed_seeds_are_the_generated_ones() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus");
    let write = std::env::var_os("FUZZ_SEEDS_WRITE").is_some();
    for (target, name, bytes) in predict_tests::fuzzing::seeds() {
        let path = root.join(target).join(&name);
        if write {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &bytes).unwrap();
            continue;
        }
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (FUZZ_SEEDS_WRITE=1 writes it)", path.display()));
        assert!(
            committed == bytes,
            "{} differs from its generation",
            path.display()
        );
    }
}

/// The shared third-party characters and takes (`../shared/assets/`), whole, cut short and with
/// bytes overwritten, through the loader targets: the damaged copies are made here and never
/// kept, so no shared file is copied into the repository.
#[test]
fn damaged_copies_of_the_shared_assets_hold() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/assets");
    let mut files: Vec<(PathBuf, &[&str])> = Vec::new();
    for (dir, ext, targets) in [
        (
            "characters",
            "glb",
            &["gltf_terrain", "gltf_animation"] as &[&str],
        ),
        ("mocap-bandai", "bvh", &["bvh"]),
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == ext) {
                files.push((p, targets));
            }
        }
    }
    files.sort();
    if files.is_empty() {
        eprintln!("no shared assets at {}: nothing to damage", root.display());
        return;
    }
    for (i, (path, targets)) in files.iter().enumerate() {
        let data = std::fs::read(path).unwrap();
        let copies = predict_tests::fuzzing::damaged_copies(&data, 6, 10, 0x5EED + i as u64);
        for target in *targets {
            for (k, copy) in core::iter::once(&data).chain(&copies).enumerate() {
                let outcome = std::panic::catch_unwind(|| run(target, copy, allocations));
                assert!(
                    outcome.is_ok(),
                    "{target}: copy {k} of {} broke a property",
                    path.display()
                );
            }
        }
    }
}
