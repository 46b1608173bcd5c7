//! BVH motion capture: hierarchy, per-joint channel order, frame time; centimetres to metres.

use std::path::Path;

use glam::{Mat3, Quat, Vec3};

use crate::BakeError;

/// One channel of a BVH joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// `Xposition`.
    PosX,
    /// `Yposition`.
    PosY,
    /// `Zposition`.
    PosZ,
    /// `Xrotation` (degrees).
    RotX,
    /// `Yrotation` (degrees).
    RotY,
    /// `Zrotation` (degrees).
    RotZ,
}

/// A joint of the hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Index of the parent joint (`None` for the root).
    pub parent: Option<usize>,
    /// Offset from the parent, metres.
    pub offset: Vec3,
    /// Channels, in file order.
    pub channels: Vec<Channel>,
    /// Index of this joint's first channel in a frame's values.
    pub first_channel: usize,
}

/// A parsed BVH file.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// Joints in file order (parents before children). End sites are not joints.
    pub joints: Vec<Joint>,
    /// Seconds per frame.
    pub frame_time: f32,
    /// Channel values per frame (positions converted to metres, rotations in degrees).
    pub frames: Vec<Vec<f32>>,
}

/// Metres per BVH unit (the Bandai takes, like most BVH, are in centimetres).
pub const CENTIMETRES: f32 = 0.01;

impl Bvh {
    /// Reads and parses a BVH file; lengths are scaled by `unit` metres per file unit.
    ///
    /// # Errors
    /// [`BakeError`] naming the file and line for unreadable or malformed input.
    pub fn load(path: &Path, unit: f32) -> Result<Self, BakeError> {
        let text = std::fs::read_to_string(path).map_err(|source| BakeError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, unit).map_err(|(line, message)| BakeError::Parse {
            path: path.to_path_buf(),
            line,
            message,
        })
    }

    /// Parses BVH text. Errors are `(line number, message)`.
    ///
    /// # Errors
    /// The first line that does not fit the BVH grammar, a NaN or infinite value, a frame with
    /// the wrong number of values, or no frames.
    pub fn parse(text: &str, unit: f32) -> Result<Self, (usize, String)> {
        let mut tokens = text
            .lines()
            .enumerate()
            .flat_map(|(i, l)| l.split_whitespace().map(move |t| (i + 1, t)))
            .peekable();
        // The end of the file is after its last line.
        let end = text.lines().count().max(1);
        let mut next = |what: &str| {
            tokens
                .next()
                .ok_or((end, format!("unexpected end of file, expected {what}")))
        };
        let (line, t) = next("HIERARCHY")?;
        if t != "HIERARCHY" {
            return Err((line, format!("expected HIERARCHY, found `{t}`")));
        }
        let mut joints: Vec<Joint> = Vec::new();
        let mut stack: Vec<Option<usize>> = Vec::new(); // None: an End Site block
        let mut channel_count = 0usize;
        let number = |(line, t): (usize, &str)| -> Result<f32, (usize, String)> {
            let v: f32 = t
                .parse()
                .map_err(|_| (line, format!("`{t}` is not a number")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err((line, format!("`{t}` is not finite")))
            }
        };
        loop {
            let (line, t) = next("a joint or MOTION")?;
            match t {
                "ROOT" | "JOINT" => {
                    let (_, name) = next("a joint name")?;
                    let parent = stack.iter().rev().find_map(|s| *s);
                    if t == "JOINT" && parent.is_none() {
                        return Err((line, format!("joint `{name}` is outside the root")));
                    }
                    let (l, brace) = next("{")?;
                    if brace != "{" {
                        return Err((l, format!("expected {{ after joint `{name}`")));
                    }
                    joints.push(Joint {
                        name: name.to_string(),
                        parent,
                        offset: Vec3::ZERO,
                        channels: Vec::new(),
                        first_channel: channel_count,
                    });
                    stack.push(Some(joints.len() - 1));
                }
                "End" => {
                    let (l, site) = next("Site")?;
                    let (l2, brace) = next("{")?;
                    if site != "Site" || brace != "{" {
                        return Err((l.max(l2), "expected `End Site {`".into()));
                    }
                    stack.push(None);
                }
                "OFFSET" => {
                    let v = Vec3::new(
                        number(next("x")?)?,
                        number(next("y")?)?,
                        number(next("z")?)?,
                    ) * unit;
                    if let Some(Some(j)) = stack.last() {
                        joints[*j].offset = v;
                    }
                }
                "CHANNELS" => {
                    let (l, n) = next("a channel count")?;
                    let n: usize = n
                        .parse()
                        .map_err(|_| (l, format!("`{n}` is not a channel count")))?;
                    let Some(Some(j)) = stack.last().copied() else {
                        return Err((l, "CHANNELS outside a joint".into()));
                    };
                    for _ in 0..n {
                        let (l, c) = next("a channel name")?;
                        let ch = match c {
                            "Xposition" => Channel::PosX,
                            "Yposition" => Channel::PosY,
                            "Zposition" => Channel::PosZ,
                            "Xrotation" => Channel::RotX,
                            "Yrotation" => Channel::RotY,
                            "Zrotation" => Channel::RotZ,
                            other => return Err((l, format!("unknown channel `{other}`"))),
                        };
                        joints[j].channels.push(ch);
                    }
                    channel_count += n;
                }
                "}" => {
                    if stack.pop().is_none() {
                        return Err((line, "unbalanced }".into()));
                    }
                }
                "MOTION" => break,
                other => return Err((line, format!("unexpected `{other}` in the hierarchy"))),
            }
        }
        if joints.is_empty() {
            return Err((0, "the hierarchy has no joints".into()));
        }
        let (l, t) = next("Frames:")?;
        if t != "Frames:" {
            return Err((l, format!("expected `Frames:`, found `{t}`")));
        }
        let (l, n) = next("a frame count")?;
        let frame_count: usize = n
            .parse()
            .map_err(|_| (l, format!("`{n}` is not a frame count")))?;
        let (l, a) = next("Frame Time:")?;
        let (l2, b) = next("Frame Time:")?;
        if a != "Frame" || b != "Time:" {
            return Err((l.max(l2), "expected `Frame Time:`".into()));
        }
        let frame_time = number(next("a frame time")?)?;
        if frame_time <= 0.0 {
            return Err((l, "the frame time must be positive".into()));
        }
        if frame_count == 0 {
            return Err((l, "the take has no frames (zero-length clip)".into()));
        }
        let is_position: Vec<bool> = joints
            .iter()
            .flat_map(|j| {
                j.channels
                    .iter()
                    .map(|c| matches!(c, Channel::PosX | Channel::PosY | Channel::PosZ))
            })
            .collect();
        if channel_count == 0 {
            return Err((l, "the hierarchy has no channels".into()));
        }
        // The declared count is not trusted for memory: a frame's values take at least two
        // bytes each, so no more frames than that fit in the text are made room for.
        let mut frames = Vec::with_capacity(frame_count.min(text.len() / (2 * channel_count) + 1));
        for f in 0..frame_count {
            let mut values = Vec::with_capacity(channel_count);
            for (c, pos) in is_position.iter().enumerate() {
                let tok = next("a channel value").map_err(|(line, m)| {
                    (
                        line,
                        format!("frame {f}: {m} ({} of {channel_count} values)", c),
                    )
                })?;
                let v = number(tok)?;
                values.push(if *pos { v * unit } else { v });
            }
            frames.push(values);
        }
        Ok(Self {
            joints,
            frame_time,
            frames,
        })
    }

    /// Index of the joint called `name`.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Length of the take, seconds (first frame at 0).
    #[must_use]
    pub fn length(&self) -> f32 {
        (self.frames.len().saturating_sub(1)) as f32 * self.frame_time
    }

    /// World positions and rotations of every joint at `frame`.
    ///
    /// A joint with position channels takes them as its local translation (they replace the
    /// offset, as the Bandai takes and most exporters write them); rotations compose in channel
    /// order (`Zrotation Xrotation Yrotation` is `Rz·Rx·Ry`).
    #[must_use]
    pub fn pose(&self, frame: usize) -> Vec<(Vec3, Quat)> {
        let values = &self.frames[frame.min(self.frames.len() - 1)];
        let mut out: Vec<(Vec3, Quat)> = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let mut t = j.offset;
            let mut has_pos = [false; 3];
            let mut r = Quat::IDENTITY;
            for (k, c) in j.channels.iter().enumerate() {
                let v = values[j.first_channel + k];
                match c {
                    Channel::PosX | Channel::PosY | Channel::PosZ => {
                        let axis = match c {
                            Channel::PosX => 0,
                            Channel::PosY => 1,
                            _ => 2,
                        };
                        if !has_pos[axis] {
                            t[axis] = 0.0;
                            has_pos[axis] = true;
                        }
                        t[axis] += v;
                    }
                    Channel::RotX => r *= Quat::from_rotation_x(v.to_radians()),
                    Channel::RotY => r *= Quat::from_rotation_y(v.to_radians()),
                    Channel::RotZ => r *= Quat::from_rotation_z(v.to_radians()),
                }
            }
            let world = match j.parent {
                Some(p) => {
                    let (pp, pr) = out[p];
                    (pp + pr * t, pr * r)
                }
                None => (t, r),
            };
            out.push(world);
        }
        out
    }

    /// World rotation of a joint as a matrix (for headings).
    #[must_use]
    pub fn rotation_matrix(rotation: Quat) -> Mat3 {
        Mat3::from_quat(rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 100 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT Leg\n {\n  OFFSET 0 -50 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n0 100 0 0 0 0 0 0 0\n10 100 0 0 90 0 0 0 0\n";

    #[test]
    fn bvh_parses_and_poses() {
        let b = Bvh::parse(TINY, CENTIMETRES).unwrap();
        assert_eq!(b.joints.len(), 2);
        assert_eq!(b.joints[1].parent, Some(0));
        assert_eq!(b.frames.len(), 2);
        assert!((b.length() - 0.5).abs() < 1e-6);
        let p = b.pose(0);
        assert!((p[1].0 - Vec3::new(0.0, 0.5, 0.0)).length() < 1e-6);
        // Frame 1: the hips pitch 90° about X, so the leg (0, −0.5, 0) turns to (0, 0, −0.5).
        let p = b.pose(1);
        assert!((p[0].0 - Vec3::new(0.1, 1.0, 0.0)).length() < 1e-6);
        assert!(
            (p[1].0 - Vec3::new(0.1, 1.0, -0.5)).length() < 1e-5,
            "{}",
            p[1].0
        );
    }

    #[test]
    fn bvh_errors_name_the_line() {
        let bad = TINY.replace(
            "Zrotation Xrotation Yrotation\n  End",
            "Zrotation Xrotation Wrotation\n  End",
        );
        let (line, msg) = Bvh::parse(&bad, CENTIMETRES).unwrap_err();
        assert_eq!(line, 9);
        assert!(msg.contains("Wrotation"), "{msg}");
        let nan = TINY.replace("10 100 0", "NaN 100 0");
        assert!(
            Bvh::parse(&nan, CENTIMETRES)
                .unwrap_err()
                .1
                .contains("not finite")
        );
        let short = TINY.replace("10 100 0 0 90 0 0 0 0\n", "10 100 0\n");
        assert!(
            Bvh::parse(&short, CENTIMETRES)
                .unwrap_err()
                .1
                .contains("frame 1")
        );
        let empty = TINY.replace("Frames: 2", "Frames: 0");
        assert!(
            Bvh::parse(&empty, CENTIMETRES)
                .unwrap_err()
                .1
                .contains("zero-length")
        );
    }
}
