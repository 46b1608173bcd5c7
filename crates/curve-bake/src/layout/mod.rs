//! The curve-asset layout (SPEC §2.3) and character bindings (SPEC §2.4).
//!
//! For a clip at `.../Male_01/Animation/EA_GU/Run/AS.bvh` the curves live beside the clip's
//! folder in `EA_GU/Male_01_EA_GU_RunCurves/`, one folder per direction inside:
//! `Run_F`, `Run_B`, `Run_LF`, `Run_RF`, `Run_LB`, `Run_RB`.

mod binding;

use std::path::{Path, PathBuf};

use predict_core::clip::Direction;

pub use binding::{BindRequest, bind};

use crate::BakeError;

/// The curves folder for a clip: `<4th parent>_<2nd parent>_<1st parent>Curves`, beside the
/// clip's folder.
///
/// # Errors
/// [`BakeError::Layout`] when the clip has fewer than four parent folders.
pub fn curves_folder(clip: &Path) -> Result<PathBuf, BakeError> {
    let parents: Vec<&Path> = clip.ancestors().skip(1).take(4).collect();
    let name = |p: &Path| p.file_name().and_then(|n| n.to_str()).map(str::to_string);
    let names: Vec<String> = parents.iter().filter_map(|p| name(p)).collect();
    if names.len() < 4 {
        return Err(BakeError::Layout {
            path: clip.to_path_buf(),
            message: "the layout needs four parent folders (…/<4th>/<3rd>/<2nd>/<1st>/clip)".into(),
        });
    }
    let folder = format!("{}_{}_{}Curves", names[3], names[1], names[0]);
    Ok(parents[1].join(folder))
}

/// The direction folder inside a curves folder: `<1st parent>_<Dir>` (`Run_LF`).
///
/// # Errors
/// As [`curves_folder`].
pub fn direction_folder(clip: &Path, direction: Direction) -> Result<PathBuf, BakeError> {
    let first = clip
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .unwrap_or("Clip")
        .to_string();
    Ok(curves_folder(clip)?.join(format!("{first}_{}", direction.suffix())))
}

/// The direction a clip's name declares: a final `_F`, `_B`, `_LF`/`_L`, `_RF`/`_R`, `_LB` or
/// `_RB` token (`Run_LF.bvh`, `walk_RB.glb`), else words (`back`, `left`, `right`), else `None`.
#[must_use]
pub fn direction_of(name: &str) -> Option<Direction> {
    let stem = Path::new(name)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(name);
    let last = stem.rsplit(['_', '-', ' ']).next().unwrap_or("");
    if let Some(d) = Direction::parse(last) {
        return Some(d);
    }
    let lower = stem.to_ascii_lowercase();
    if lower.contains("back") {
        Some(Direction::B)
    } else if lower.contains("left") {
        Some(Direction::LF)
    } else if lower.contains("right") {
        Some(Direction::RF)
    } else if lower.contains("forward") || lower.contains("fwd") {
        Some(Direction::F)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_matches_the_seed_example() {
        let clip = Path::new("/Game/Model/Character/Male_01/Animation/EA_GU/Run/AS.bvh");
        assert_eq!(
            curves_folder(clip).unwrap(),
            Path::new("/Game/Model/Character/Male_01/Animation/EA_GU/Male_01_EA_GU_RunCurves")
        );
        assert_eq!(
            direction_folder(clip, Direction::LF).unwrap(),
            Path::new(
                "/Game/Model/Character/Male_01/Animation/EA_GU/Male_01_EA_GU_RunCurves/Run_LF"
            )
        );
        assert!(curves_folder(Path::new("a/b/clip.bvh")).is_err());
    }

    #[test]
    fn direction_from_names() {
        assert_eq!(direction_of("Run_LF.bvh"), Some(Direction::LF));
        assert_eq!(direction_of("walk_L.glb"), Some(Direction::LF));
        assert_eq!(direction_of("walk_R"), Some(Direction::RF));
        assert_eq!(direction_of("Jog_RB.bvh"), Some(Direction::RB));
        assert_eq!(direction_of("walk-back_normal_001.bvh"), Some(Direction::B));
        assert_eq!(direction_of("idle.bvh"), None);
    }
}
