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
    /// Toe (`Toes`, `Ball`, `ToeBase`).
    pub toe: usize,
}

/// The joints a bake reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoneMap {
    /// The pelvis (hips) joint; the root is its projection onto the ground.
    pub pelvis: usize,
    /// Legs, left first then right.
    pub feet: Vec<FootBones>,
}

/// Name patterns per role, tried in order (case-insensitive, whole name).
const PELVIS: &[&str] = &["hips", "pelvis", "mixamorig:hips", "hip"];
const SIDES: [(&str, &str); 2] = [("l", "left"), ("r", "right")];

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

impl BoneMap {
    /// Finds the pelvis and both legs by common naming (`Foot_L`/`Toes_L`,
    /// `mixamorig:LeftFoot`/`LeftToeBase`, `FootL`, …).
    ///
    /// # Errors
    /// [`BakeError::MissingJoint`] naming the role and listing the joints `names` has.
    pub fn detect(names: &[&str], path: &Path) -> Result<Self, BakeError> {
        let find = |cands: &[String]| {
            cands
                .iter()
                .find_map(|c| names.iter().position(|n| n.eq_ignore_ascii_case(c)))
        };
        let missing = |role: String| BakeError::MissingJoint {
            path: path.to_path_buf(),
            role,
            joints: names.join(", "),
        };
        let pelvis = find(&PELVIS.iter().map(|s| (*s).to_string()).collect::<Vec<_>>())
            .ok_or_else(|| missing("the pelvis (hips)".into()))?;
        let mut feet = Vec::new();
        for side in SIDES {
            let mut bones = [0usize; 4];
            for (k, role) in ["hip", "knee", "ankle", "toe"].iter().enumerate() {
                bones[k] = find(&candidates(role, side))
                    .ok_or_else(|| missing(format!("the {} {role}", side.1)))?;
            }
            feet.push(FootBones {
                hip: bones[0],
                knee: bones[1],
                ankle: bones[2],
                toe: bones[3],
            });
        }
        Ok(Self { pelvis, feet })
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
                toe: 5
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
        assert_eq!(m.feet[1].toe, 8);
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
