//! Which joints are the hips and each foot's hip, knee, ankle and toe.

use std::path::Path;

use crate::BakeError;

/// The joints of one leg, by index into the skeleton's joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FootBones {
    /// Upper leg root.
    pub hip: usize,
    /// Knee.
    pub knee: usize,
    /// Ankle (`Foot`, `Ankle`).
    pub ankle: usize,
    /// Toe (`Toes`, `Ball`, `ToeBase`); `None` when the skeleton has no toe joint (a point
    /// ahead of the ankle is then derived from the ankle's own rotation, see
    /// [`crate::bake`]).
    pub toe: Option<usize>,
}

/// The joints a bake reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoneMap {
    /// The pelvis (hips) joint; the root is its projection onto the ground.
    pub pelvis: usize,
    /// Legs: left then right; for a quadruped the hind legs, then the front legs (left, right).
    pub feet: Vec<FootBones>,
}

/// A bone mapping file: joint names for the pelvis and every leg, overriding detection.
///
/// ```json
/// { "pelvis": "Hips",
///   "feet": [ { "hip": "UpperLegL", "knee": "LowerLegL", "ankle": "FootL", "toe": null },
///             { "hip": "UpperLegR", "knee": "LowerLegR", "ankle": "FootR" } ] }
/// ```
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MappingFile {
    /// The pelvis joint.
    pub pelvis: String,
    /// Legs in the order of [`BoneMap::feet`].
    pub feet: Vec<MappedLeg>,
}

/// One leg of a [`MappingFile`].
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MappedLeg {
    /// Upper-leg joint.
    pub hip: String,
    /// Knee joint.
    pub knee: String,
    /// Ankle joint.
    pub ankle: String,
    /// Toe joint, if the skeleton has one.
    #[serde(default)]
    pub toe: Option<String>,
}

/// Name patterns per role, tried in order (case-insensitive, whole name).
const PELVIS: &[&str] = &["hips", "pelvis", "mixamorig:hips", "hip"];
const SIDES: [(&str, &str); 2] = [("l", "left"), ("r", "right")];

/// Prefixes per role and side for skeletons that number their joints (`leg_joint_L_1` …, Fox's
/// `b_LeftLeg01_015` …); the first joint whose name starts with one is taken.
fn numbered(role: &str, side: (&str, &str)) -> Vec<String> {
    let (s, long) = side;
    let su = s.to_uppercase();
    let longc = format!("{}{}", long[..1].to_uppercase(), &long[1..]);
    match role {
        "hip" => vec![format!("leg_joint_{su}_1"), format!("b_{longc}Leg01_")],
        "knee" => vec![format!("leg_joint_{su}_2"), format!("b_{longc}Leg02_")],
        "ankle" => vec![format!("leg_joint_{su}_3"), format!("b_{longc}Foot01_")],
        _ => vec![format!("leg_joint_{su}_5"), format!("b_{longc}Foot02_")],
    }
}

/// Front legs of a quadruped: the arm chains (`UpperArm`, `ForeArm`/`LowerArm`, `Hand`/`Palm`).
fn arm_candidates(role: &str, side: (&str, &str)) -> Vec<String> {
    let (s, long) = side;
    let su = s.to_uppercase();
    let longc = format!("{}{}", long[..1].to_uppercase(), &long[1..]);
    let base: &[&str] = match role {
        "hip" => &["UpperArm", "Arm"],
        "knee" => &["ForeArm", "LowerArm"],
        _ => &["Hand", "Palm"],
    };
    let mut out = Vec::new();
    for b in base {
        out.push(format!("{b}_{su}"));
        out.push(format!("{b}{su}"));
        out.push(format!("{longc}{b}"));
        out.push(format!("mixamorig:{longc}{b}"));
        out.push(format!("b_{longc}{b}_"));
    }
    out
}

fn candidates(role: &str, side: (&str, &str)) -> Vec<String> {
    let (s, long) = side;
    let su = s.to_uppercase();
    let longc = format!("{}{}", long[..1].to_uppercase(), &long[1..]);
    let base: &[&str] = match role {
        "hip" => &["UpperLeg", "Thigh", "UpLeg", "LeftUpLeg"],
        "knee" => &["LowerLeg", "Shin", "Leg", "Calf", "Knee"],
        "ankle" => &["Foot", "Ankle"],
        _ => &["Toes", "Toe", "Ball", "ToeBase"],
    };
    let mut out = Vec::new();
    for b in base {
        out.push(format!("{b}_{su}"));
        out.push(format!("{b}{su}"));
        out.push(format!("{su}_{b}"));
        out.push(format!("{longc}{b}"));
        out.push(format!("mixamorig:{longc}{b}"));
        out.push(format!("{b}.{su}"));
    }
    out
}

/// Finds the first name equal to a candidate (case-insensitive), or else the first starting
/// with one that ends in `_` (a numbered family).
fn find(names: &[&str], cands: &[String]) -> Option<usize> {
    cands
        .iter()
        .find_map(|c| names.iter().position(|n| n.eq_ignore_ascii_case(c)))
        .or_else(|| {
            cands.iter().filter(|c| c.ends_with('_')).find_map(|c| {
                let c = c.to_ascii_lowercase();
                names
                    .iter()
                    .position(|n| n.to_ascii_lowercase().starts_with(&c))
            })
        })
}

impl BoneMap {
    /// Finds the pelvis and both legs by common naming (`Foot_L`/`Toes_L`,
    /// `mixamorig:LeftFoot`/`LeftToeBase`, `FootL`, `leg_joint_L_3`, `b_LeftFoot01_017`, …).
    ///
    /// # Errors
    /// [`BakeError::MissingJoint`] naming the role and listing the joints `names` has.
    pub fn detect(names: &[&str], path: &Path) -> Result<Self, BakeError> {
        Self::detect_with_parents(names, None, path)
    }

    /// As [`detect`](Self::detect); with the joints' parents (indices into `names`), a skeleton
    /// without a joint named like a pelvis uses the parent the two upper legs share. A leg
    /// without a toe joint gets `toe: None`.
    ///
    /// # Errors
    /// [`BakeError::MissingJoint`] naming the role and listing the joints `names` has.
    pub fn detect_with_parents(
        names: &[&str],
        parents: Option<&[Option<usize>]>,
        path: &Path,
    ) -> Result<Self, BakeError> {
        let missing = |role: String| BakeError::MissingJoint {
            path: path.to_path_buf(),
            role,
            joints: names.join(", "),
        };
        let mut feet = Vec::new();
        for side in SIDES {
            let mut bones = [0usize; 3];
            for (k, role) in ["hip", "knee", "ankle"].iter().enumerate() {
                let mut cands = candidates(role, side);
                cands.extend(numbered(role, side));
                bones[k] =
                    find(names, &cands).ok_or_else(|| missing(format!("the {} {role}", side.1)))?;
            }
            let mut toe = candidates("toe", side);
            toe.extend(numbered("toe", side));
            feet.push(FootBones {
                hip: bones[0],
                knee: bones[1],
                ankle: bones[2],
                toe: find(names, &toe),
            });
        }
        let named = find(
            names,
            &PELVIS
                .iter()
                .map(|s| (*s).to_string())
                .chain(["b_Hip_".to_string()])
                .collect::<Vec<_>>(),
        );
        let shared = parents.and_then(|p| {
            let (l, r) = (p.get(feet[0].hip).copied()?, p.get(feet[1].hip).copied()?);
            if l == r { l } else { None }
        });
        let pelvis = named
            .or(shared)
            .ok_or_else(|| missing("the pelvis (hips)".into()))?;
        Ok(Self { pelvis, feet })
    }

    /// The front legs of a quadruped by the arm chains (left, right), if the skeleton has them.
    /// A biped has them too: the bake takes them as feet only when the hands reach the ground.
    #[must_use]
    pub fn front_legs(names: &[&str]) -> Option<[FootBones; 2]> {
        let leg = |side| {
            Some(FootBones {
                hip: find(names, &arm_candidates("hip", side))?,
                knee: find(names, &arm_candidates("knee", side))?,
                ankle: find(names, &arm_candidates("ankle", side))?,
                toe: None,
            })
        };
        Some([leg(SIDES[0])?, leg(SIDES[1])?])
    }

    /// The mapping a [`MappingFile`] names.
    ///
    /// # Errors
    /// [`BakeError::MissingJoint`] for a name the skeleton does not have (listing the joints
    /// it has), [`BakeError::Parse`] for a mapping with no legs or more than four.
    pub fn from_mapping(
        mapping: &MappingFile,
        names: &[&str],
        path: &Path,
    ) -> Result<Self, BakeError> {
        let index = |name: &str, role: String| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| BakeError::MissingJoint {
                    path: path.to_path_buf(),
                    role: format!("{role} `{name}` (from the mapping file)"),
                    joints: names.join(", "),
                })
        };
        if mapping.feet.is_empty() || mapping.feet.len() > predict_core::phase::MAX_FEET {
            return Err(BakeError::Parse {
                path: path.to_path_buf(),
                line: 0,
                message: format!(
                    "the mapping names {} legs; 1 to {} are supported",
                    mapping.feet.len(),
                    predict_core::phase::MAX_FEET
                ),
            });
        }
        let mut feet = Vec::new();
        for (i, leg) in mapping.feet.iter().enumerate() {
            feet.push(FootBones {
                hip: index(&leg.hip, format!("leg {i} hip"))?,
                knee: index(&leg.knee, format!("leg {i} knee"))?,
                ankle: index(&leg.ankle, format!("leg {i} ankle"))?,
                toe: match &leg.toe {
                    Some(t) => Some(index(t, format!("leg {i} toe"))?),
                    None => None,
                },
            });
        }
        Ok(Self {
            pelvis: index(&mapping.pelvis, "the pelvis".into())?,
            feet,
        })
    }

    /// Reads a [`MappingFile`] (JSON).
    ///
    /// # Errors
    /// [`BakeError::Io`] or [`BakeError::Parse`] naming the file.
    pub fn read_mapping(path: &Path) -> Result<MappingFile, BakeError> {
        let text = std::fs::read_to_string(path).map_err(|source| BakeError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| BakeError::Parse {
            path: path.to_path_buf(),
            line: e.line(),
            message: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bone_map_detects_bandai_and_mixamo_names() {
        let bandai = [
            "joint_Root",
            "Hips",
            "UpperLeg_L",
            "LowerLeg_L",
            "Foot_L",
            "Toes_L",
            "UpperLeg_R",
            "LowerLeg_R",
            "Foot_R",
            "Toes_R",
        ];
        let m = BoneMap::detect(&bandai, Path::new("x.bvh")).unwrap();
        assert_eq!(m.pelvis, 1);
        assert_eq!(
            m.feet[0],
            FootBones {
                hip: 2,
                knee: 3,
                ankle: 4,
                toe: Some(5)
            }
        );
        let mixamo = [
            "mixamorig:Hips",
            "mixamorig:LeftUpLeg",
            "mixamorig:LeftLeg",
            "mixamorig:LeftFoot",
            "mixamorig:LeftToeBase",
            "mixamorig:RightUpLeg",
            "mixamorig:RightLeg",
            "mixamorig:RightFoot",
            "mixamorig:RightToeBase",
        ];
        let m = BoneMap::detect(&mixamo, Path::new("x.glb")).unwrap();
        assert_eq!(m.feet[1].toe, Some(8));
    }

    #[test]
    fn bone_map_error_lists_the_joints() {
        let err = BoneMap::detect(&["Hips", "Spine"], Path::new("a.bvh"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("a.bvh") && err.contains("left hip") && err.contains("Hips, Spine"),
            "{err}"
        );
    }
}
