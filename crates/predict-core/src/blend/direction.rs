//! Direction weights from a velocity, as ALS's `VelocityBlend`.

use glam::Vec3;

use crate::clip::Direction;

/// Which way the hips face while strafing: picks the `LF`/`RF` or the `LB`/`RB` clips.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum HipFacing {
    /// Hips face forward: lateral motion uses `LF` and `RF`.
    #[default]
    Forward,
    /// Hips face backward: lateral motion uses `LB` and `RB`.
    Backward,
}

/// Weights of the six directional clips, indexed by [`Direction::index`]; they sum to 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionWeights(pub [f32; 6]);

impl DirectionWeights {
    /// ALS's `VelocityBlend`: the horizontal velocity direction in root space (+Z forward, +X
    /// left), divided by the sum of its absolute components, gives forward, backward, left and
    /// right weights; left and right go to the hips-forward or hips-backward clips by `hips`.
    /// A zero or non-finite velocity gives all weight to `F` (standing facing forward).
    #[must_use]
    pub fn from_velocity(velocity_root_space: Vec3, hips: HipFacing) -> Self {
        let (x, z) = (velocity_root_space.x, velocity_root_space.z);
        let sum = x.abs() + z.abs();
        let mut w = [0.0; 6];
        if !(sum > 0.0 && sum.is_finite()) {
            w[Direction::F.index()] = 1.0;
            return Self(w);
        }
        let (x, z) = (x / sum, z / sum);
        let (left, right) = match hips {
            HipFacing::Forward => (Direction::LF, Direction::RF),
            HipFacing::Backward => (Direction::LB, Direction::RB),
        };
        w[Direction::F.index()] = z.max(0.0);
        w[Direction::B.index()] = (-z).max(0.0);
        w[left.index()] = x.max(0.0);
        w[right.index()] = (-x).max(0.0);
        Self(w)
    }

    /// The weight of one direction.
    #[must_use]
    pub fn get(&self, direction: Direction) -> f32 {
        self.0[direction.index()]
    }

    /// The final clip weights `B_n`: these direction weights times a state-machine weight
    /// (e.g. the walk or run state's share of the gait blend).
    #[must_use]
    pub fn scaled(&self, state_weight: f32) -> [f32; 6] {
        self.0.map(|w| w * state_weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_weights_follow_velocity() {
        let f = DirectionWeights::from_velocity(Vec3::Z * 2.0, HipFacing::Forward);
        assert_eq!(f.get(Direction::F), 1.0);
        let diag = DirectionWeights::from_velocity(Vec3::new(1.0, 0.0, -1.0), HipFacing::Backward);
        assert_eq!(diag.get(Direction::B), 0.5);
        assert_eq!(diag.get(Direction::LB), 0.5);
        let right = DirectionWeights::from_velocity(Vec3::new(-3.0, 5.0, 0.0), HipFacing::Forward);
        assert_eq!(right.get(Direction::RF), 1.0);
        let idle = DirectionWeights::from_velocity(Vec3::ZERO, HipFacing::Forward);
        assert_eq!(idle.get(Direction::F), 1.0);
        assert_eq!(
            DirectionWeights::from_velocity(Vec3::NAN, HipFacing::Forward).get(Direction::F),
            1.0
        );
        assert_eq!(f.scaled(0.5)[0], 0.5);
    }
}
