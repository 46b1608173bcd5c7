//! Binding curve folders to a character (the seed's `SetProperties`).
//!
//! A character file is JSON: `{"states": {"normal": {"walk": {"F": "…/Walk_F", …, "RB": "…"},
//! "run": {…}}, "relax_rifle": {…}, "guard_rifle": {…}}}`. [`bind`] sets one state's walk or run
//! record from a curves folder and keeps everything else in the file as it was. A map file takes
//! a character type to its file (`{"Male_01": "characters/male_01.json"}`), as the seed's map
//! from character type to animation blueprint.

use std::path::{Path, PathBuf};

use predict_core::clip::Direction;
use serde_json::{Map, Value};

use crate::BakeError;

/// One binding to make.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BindRequest {
    /// The map file: character type → character file (relative paths are relative to the map).
    pub map: PathBuf,
    /// The character type, a key of the map.
    pub character: String,
    /// Behaviour state (`normal`, `relax_rifle`, `guard_rifle`, or any other).
    pub state: String,
    /// `walk` or `run`.
    pub gait: String,
    /// The curves folder holding the six `<Gait>_<Dir>` folders.
    pub curves: PathBuf,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BakeError + '_ {
    move |source| BakeError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn bad(path: &Path, message: impl Into<String>) -> BakeError {
    BakeError::Layout {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Sets `state.gait` of the character's file to the six direction folders found in
/// `request.curves`, writing the file atomically; returns the character file's path.
///
/// # Errors
/// [`BakeError::Layout`] naming the file for an unknown character, a gait other than walk/run,
/// a curves folder lacking a direction, or a file that is not a JSON object; [`BakeError::Io`].
pub fn bind(request: &BindRequest) -> Result<PathBuf, BakeError> {
    if request.gait != "walk" && request.gait != "run" {
        return Err(bad(
            &request.curves,
            format!("gait `{}` is neither walk nor run", request.gait),
        ));
    }
    let map_text = std::fs::read_to_string(&request.map).map_err(io(&request.map))?;
    let map: Value =
        serde_json::from_str(&map_text).map_err(|e| bad(&request.map, e.to_string()))?;
    let Some(file) = map.get(&request.character).and_then(Value::as_str) else {
        let known: Vec<&str> = map
            .as_object()
            .map(|m| m.keys().map(String::as_str).collect())
            .unwrap_or_default();
        return Err(bad(
            &request.map,
            format!(
                "no character `{}`; the map has: {}",
                request.character,
                known.join(", ")
            ),
        ));
    };
    let character = request
        .map
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(file);
    // The six direction folders, named `<anything>_<Dir>` (L and R accepted for LF and RF).
    let mut record = Map::new();
    let entries = std::fs::read_dir(&request.curves).map_err(io(&request.curves))?;
    for e in entries {
        let e = e.map_err(io(&request.curves))?;
        let name = e.file_name().to_string_lossy().to_string();
        if !e.path().is_dir() {
            continue;
        }
        if let Some(d) = name.rsplit('_').next().and_then(Direction::parse) {
            record.insert(
                d.suffix().to_string(),
                Value::String(e.path().to_string_lossy().to_string()),
            );
        }
    }
    let missing: Vec<&str> = Direction::ALL
        .iter()
        .map(|d| d.suffix())
        .filter(|d| !record.contains_key(*d))
        .collect();
    if !missing.is_empty() {
        return Err(bad(
            &request.curves,
            format!("no folder for direction(s) {}", missing.join(", ")),
        ));
    }
    let mut doc: Value = match std::fs::read_to_string(&character) {
        Ok(text) => serde_json::from_str(&text).map_err(|e| bad(&character, e.to_string()))?,
        Err(e) if is_not_found(&e) => Value::Object(Map::new()),
        Err(e) => return Err(io(&character)(e)),
    };
    let root = doc
        .as_object_mut()
        .ok_or_else(|| bad(&character, "the character file is not a JSON object"))?;
    let states = root
        .entry("states")
        .or_insert_with(|| Value::Object(Map::new()));
    let states = states
        .as_object_mut()
        .ok_or_else(|| bad(&character, "`states` is not an object"))?;
    let state = states
        .entry(request.state.clone())
        .or_insert_with(|| Value::Object(Map::new()));
    let state = state.as_object_mut().ok_or_else(|| {
        bad(
            &character,
            format!("state `{}` is not an object", request.state),
        )
    })?;
    state.insert(request.gait.clone(), Value::Object(record));
    let text = serde_json::to_string_pretty(&doc).expect("JSON values serialise");
    let tmp = character.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(io(&character))?;
    std::fs::rename(&tmp, &character).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(&character)(e)
    })?;
    Ok(character)
}

/// Whether `e` says the file does not exist.
// `core::io::ErrorKind` is newer than this crate's Rust 1.88.
#[allow(clippy::std_instead_of_core)]
fn is_not_found(e: &std::io::Error) -> bool {
    e.kind() == std::io::ErrorKind::NotFound
}
