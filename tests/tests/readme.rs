//! The README's code is compiled code: its "Using the core" block is the per-frame loop of
//! `crates/predict-core/examples/walk.rs` (which `cargo test` builds and the test command runs),
//! word for word.

use std::path::Path;

/// The lines between `// ANCHOR: frame` and `// ANCHOR_END: frame`, one indent level removed.
fn anchored(source: &str) -> String {
    let start = source
        .find("// ANCHOR: frame\n")
        .expect("an ANCHOR: frame line")
        + 17;
    let end = source[start..]
        .find("// ANCHOR_END: frame")
        .expect("an ANCHOR_END: frame line")
        + start;
    let body = &source[start..source[..end].rfind('\n').unwrap() + 1];
    body.lines()
        .map(|l| l.strip_prefix("    ").unwrap_or(l))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The first ```rust block after `heading`.
fn block_after<'a>(markdown: &'a str, heading: &str) -> &'a str {
    let at = markdown
        .find(heading)
        .unwrap_or_else(|| panic!("no {heading:?}"));
    let rest = &markdown[at..];
    let start = rest.find("```rust\n").expect("a rust block") + 8;
    let end = rest[start..].find("```\n").expect("the block's end") + start;
    &rest[start..end]
}

#[test]
fn the_readme_shows_the_example_as_compiled() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example =
        std::fs::read_to_string(root.join("crates/predict-core/examples/walk.rs")).unwrap();
    let shown = block_after(&readme, "## Using the core");
    let compiled = anchored(&example);
    assert!(
        compiled.contains("ik.update("),
        "the anchor holds the frame"
    );
    assert_eq!(
        shown, compiled,
        "README.md's \"Using the core\" block differs from examples/walk.rs's anchored lines"
    );
}
