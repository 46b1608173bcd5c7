//! The sync group and its un-mixing.

use core::ops::{Deref, Index};

use glam::Vec3;

use super::{BlendError, MAX_BLEND_CLIPS};

/// One value per clip of a [`SyncGroup`], in clip order; a fixed-size, allocation-free array.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerClip {
    values: [f32; MAX_BLEND_CLIPS],
    len: usize,
}

impl Deref for PerClip {
    type Target = [f32];
    #[inline]
    fn deref(&self) -> &[f32] {
        &self.values[..self.len]
    }
}

impl Index<usize> for PerClip {
    type Output = f32;
    #[inline]
    fn index(&self, i: usize) -> &f32 {
        &self.values[..self.len][i]
    }
}

/// Clips blended in one sync group: their lengths and normalised weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyncGroup {
    lengths: [f32; MAX_BLEND_CLIPS],
    weights: [f32; MAX_BLEND_CLIPS],
    len: usize,
    leader: usize,
    /// `Σ T_i·B_i` with normalised weights.
    weighted_length: f32,
}

impl SyncGroup {
    /// A group of clips with `lengths` (seconds) and blend `weights` `B_i` (the state-machine
    /// weight times the direction weight). Weights are normalised to sum to 1, as the engine
    /// does before blending; zero weights are allowed (the clip does not contribute).
    ///
    /// # Errors
    /// [`BlendError`] for no clips, too many, mismatched counts, a length that is not positive
    /// and finite, a negative or non-finite weight, or weights that are all zero.
    #[inline]
    pub fn new(lengths: &[f32], weights: &[f32]) -> Result<Self, BlendError> {
        if lengths.len() != weights.len() {
            return Err(BlendError::CountMismatch {
                lengths: lengths.len(),
                weights: weights.len(),
            });
        }
        if lengths.is_empty() {
            return Err(BlendError::Empty);
        }
        if lengths.len() > MAX_BLEND_CLIPS {
            return Err(BlendError::TooManyClips(lengths.len()));
        }
        let mut total = 0.0;
        for (index, (&t, &w)) in lengths.iter().zip(weights).enumerate() {
            if !(t.is_finite() && t > 0.0) {
                return Err(BlendError::BadLength { index });
            }
            if !(w.is_finite() && w >= 0.0) {
                return Err(BlendError::BadWeight { index });
            }
            total += w;
        }
        if !(total > 0.0 && total.is_finite()) {
            return Err(if total > 0.0 {
                BlendError::BadWeight { index: 0 }
            } else {
                BlendError::ZeroTotalWeight
            });
        }
        let mut group = Self {
            lengths: [0.0; MAX_BLEND_CLIPS],
            weights: [0.0; MAX_BLEND_CLIPS],
            len: lengths.len(),
            leader: 0,
            weighted_length: 0.0,
        };
        for i in 0..lengths.len() {
            group.lengths[i] = lengths[i];
            group.weights[i] = weights[i] / total;
            group.weighted_length += lengths[i] * group.weights[i];
            // Ties go to the first clip, so the leader is stable.
            if group.weights[i] > group.weights[group.leader] {
                group.leader = i;
            }
        }
        Ok(group)
    }

    /// Number of clips.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the group is empty (never, for a constructed group).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Index of the leader: the clip with the highest weight (the first of equals).
    #[inline]
    #[must_use]
    pub fn leader(&self) -> usize {
        self.leader
    }

    /// Normalised weights, summing to 1.
    #[inline]
    #[must_use]
    pub fn weights(&self) -> &[f32] {
        &self.weights[..self.len]
    }

    /// Clip lengths, seconds.
    #[inline]
    #[must_use]
    pub fn lengths(&self) -> &[f32] {
        &self.lengths[..self.len]
    }

    /// The sync group's common cycle length `Σ T_i·B_i`: the blend advances one cycle in that time.
    #[must_use]
    pub fn blended_length(&self) -> f32 {
        self.weighted_length
    }

    /// Each clip's own value from the blended value `C` of a curve that scales with clip length
    /// (`CurrentAnimTime`, or an `UptoDown` curve of clips placed by rule (c)):
    /// `F_n = C·T_n / Σ T_i·B_i`; the leader's value is `L = C·T_L / Σ T_i·B_i`.
    #[inline]
    #[must_use]
    pub fn unmix(&self, blended: f32) -> PerClip {
        let mut values = [0.0; MAX_BLEND_CLIPS];
        let scale = blended / self.weighted_length;
        for (v, &t) in values.iter_mut().zip(self.lengths()) {
            *v = t * scale;
        }
        PerClip {
            values,
            len: self.len,
        }
    }

    /// Every clip's time from the leader's time alone (followers keep the leader's progress).
    #[must_use]
    pub fn times_from_leader(&self, leader_time: f32) -> PerClip {
        let progress = leader_time / self.lengths[self.leader];
        let mut values = [0.0; MAX_BLEND_CLIPS];
        for (v, &t) in values.iter_mut().zip(self.lengths()) {
            *v = t * progress;
        }
        PerClip {
            values,
            len: self.len,
        }
    }

    /// Per-clip values given directly (engines such as Bevy expose each clip's time), copied into
    /// the group's fixed-size form. Extra values are ignored; missing ones are 0.
    #[inline]
    #[must_use]
    pub fn per_clip(&self, values: &[f32]) -> PerClip {
        let mut out = [0.0; MAX_BLEND_CLIPS];
        for (o, &v) in out.iter_mut().zip(values.iter().take(self.len)) {
            *o = v;
        }
        PerClip {
            values: out,
            len: self.len,
        }
    }

    /// The blended value `C = Σ B_i·v_i` of per-clip values, as the engine mixes curves.
    #[inline]
    #[must_use]
    pub fn mix(&self, per_clip: &[f32]) -> f32 {
        self.weights()
            .iter()
            .zip(per_clip)
            .map(|(w, v)| w * v)
            .sum()
    }

    /// Re-blends per-clip vectors (sampled bone positions) with the group's weights.
    #[must_use]
    pub fn reblend(&self, per_clip: &[Vec3]) -> Vec3 {
        self.weights()
            .iter()
            .zip(per_clip)
            .fold(Vec3::ZERO, |acc, (&w, &v)| acc + v * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sync_group_refuses_bad_weights() {
        assert_eq!(SyncGroup::new(&[], &[]).unwrap_err(), BlendError::Empty);
        assert_eq!(
            SyncGroup::new(&[1.0], &[0.0]).unwrap_err(),
            BlendError::ZeroTotalWeight
        );
        assert_eq!(
            SyncGroup::new(&[1.0, 1.0], &[0.5, -0.1]).unwrap_err(),
            BlendError::BadWeight { index: 1 }
        );
        assert_eq!(
            SyncGroup::new(&[1.0], &[f32::NAN]).unwrap_err(),
            BlendError::BadWeight { index: 0 }
        );
        assert_eq!(
            SyncGroup::new(&[1.0], &[f32::INFINITY]).unwrap_err(),
            BlendError::BadWeight { index: 0 }
        );
        assert_eq!(
            SyncGroup::new(&[0.0], &[1.0]).unwrap_err(),
            BlendError::BadLength { index: 0 }
        );
        assert_eq!(
            SyncGroup::new(&[1.0], &[1.0, 2.0]).unwrap_err(),
            BlendError::CountMismatch {
                lengths: 1,
                weights: 2
            }
        );
        assert_eq!(
            SyncGroup::new(&[1.0; 13], &[1.0; 13]).unwrap_err(),
            BlendError::TooManyClips(13)
        );
        // Huge finite weights that overflow the sum are refused, not turned into NaN.
        assert!(SyncGroup::new(&[1.0, 1.0], &[f32::MAX, f32::MAX]).is_err());
    }

    #[test]
    fn sync_group_leader_and_reblend() {
        let g = SyncGroup::new(&[1.0, 0.5, 0.8], &[1.0, 3.0, 0.0]).unwrap();
        assert_eq!(g.leader(), 1);
        assert_eq!(g.weights(), &[0.25, 0.75, 0.0]);
        let v = g.reblend(&[Vec3::X, Vec3::Y, Vec3::Z * 100.0]);
        assert!((v - Vec3::new(0.25, 0.75, 0.0)).length() < 1e-6);
        let t = g.times_from_leader(0.25);
        assert!((t[0] - 0.5).abs() < 1e-6 && (t[2] - 0.4).abs() < 1e-6);
    }
}
