//! Baked clips as Bevy assets: `.clip.json` and `.clip.bin`, as `curve-bake` writes them.

use bevy_asset::io::Reader;
use bevy_asset::{Asset, AssetLoader, LoadContext};
use bevy_reflect::TypePath;
use predict_core::clip::Clip;

/// A baked clip (foot phases, root-relative ankle and toe curves, root motion), loaded from a
/// `.clip.json` or `.clip.bin` file by [`BakedClipLoader`] or made in code with
/// [`BakedClip(clip)`](BakedClip).
#[derive(Asset, TypePath, Clone, Debug)]
pub struct BakedClip(pub Clip);

/// Loads `.clip.json` (JSON) and `.clip.bin` (predict-core's binary format) files as
/// [`BakedClip`]s; the format is told by the bytes, not the name. Every clip is validated as it
/// is read.
#[derive(TypePath, Default, Debug, Clone, Copy)]
pub struct BakedClipLoader;

/// Why a clip file could not be loaded: the asset path and what is wrong in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BakedClipError {
    /// The asset path.
    pub path: String,
    /// What is wrong: the byte or the JSON line and field.
    pub message: String,
}

impl core::fmt::Display for BakedClipError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

impl core::error::Error for BakedClipError {}

/// A clip from the bytes of a `.clip.json` or `.clip.bin` file; `path` names it in errors.
///
/// # Errors
/// [`BakedClipError`] naming the file and the byte, line or field at fault.
pub fn clip_from_bytes(bytes: &[u8], path: &str) -> Result<Clip, BakedClipError> {
    let refused = |message: String| BakedClipError {
        path: path.to_string(),
        message,
    };
    if predict_core::clip::binary::is_binary(bytes) {
        return Clip::from_binary(bytes).map_err(|e| refused(e.to_string()));
    }
    match core::str::from_utf8(bytes) {
        Ok(text) => serde_json::from_str(text).map_err(|e| refused(e.to_string())),
        Err(_) => Err(refused("neither a binary clip nor UTF-8 JSON".into())),
    }
}

impl AssetLoader for BakedClipLoader {
    type Asset = BakedClip;
    type Settings = ();
    type Error = BakedClipError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<BakedClip, BakedClipError> {
        let path = load_context.path().to_string();
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .await
            .map_err(|e| BakedClipError {
                path: path.clone(),
                message: e.to_string(),
            })?;
        clip_from_bytes(&bytes, &path).map(BakedClip)
    }

    fn extensions(&self) -> &[&str] {
        &["clip.json", "clip.bin"]
    }
}
