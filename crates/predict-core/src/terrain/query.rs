//! Query and hit types shared by every terrain.

use glam::{Mat3, Quat, Vec3};

use super::TerrainError;
use super::narrow::LocalHit;

/// Most boxes one [`ProfileQuery`] may sweep.
pub const MAX_PROFILE_SAMPLES: usize = 32;

/// Most rays one [`Terrain::cast_rays_down`](super::Terrain::cast_rays_down) casts.
pub const MAX_RAY_BATCH: usize = 16;

/// Checks a batch of downward rays: finite origins, a valid distance, and room for the hits.
pub(crate) fn validate_ray_batch(
    origins: &[Vec3],
    max_distance: f32,
    capacity: usize,
) -> Result<(), TerrainError> {
    for &o in origins {
        finite3(o, "origin")?;
    }
    distance(max_distance, "max_distance")?;
    let capacity = capacity.min(MAX_RAY_BATCH);
    if origins.len() > capacity {
        return Err(TerrainError::TooManySamples {
            count: origins.len(),
            capacity,
        });
    }
    Ok(())
}

/// An oriented box moving along a direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxSweep {
    /// Box centre at the start, world space.
    pub center: Vec3,
    /// Half extents along the box's own x, y, z axes, metres. Zero is allowed: with no height
    /// (`y`) the box is a flat rectangle, such as a foot's sole.
    pub half_extents: Vec3,
    /// Box orientation, world space.
    pub rotation: Quat,
    /// Direction of motion, world space; normalised by the query.
    pub direction: Vec3,
    /// Farthest distance travelled, metres.
    pub max_distance: f32,
}

impl BoxSweep {
    /// A box turned by `yaw` radians about +Y, moving straight down (−Y) for `max_distance`.
    /// These sweeps take the exact clipping narrow phase.
    #[must_use]
    pub fn vertical(center: Vec3, half_extents: Vec3, yaw: f32, max_distance: f32) -> Self {
        Self {
            center,
            half_extents,
            rotation: Quat::from_rotation_y(yaw),
            direction: Vec3::NEG_Y,
            max_distance,
        }
    }

    /// Checks every field as a [`Terrain`](super::Terrain) must before answering, and returns
    /// the unit direction: what a terrain of the game's own calls first.
    ///
    /// # Errors
    /// [`TerrainError`] naming a non-finite or negative field, or a zero direction.
    pub fn validated(&self) -> Result<Vec3, TerrainError> {
        finite3(self.center, "center")?;
        size3(self.half_extents, "half_extents")?;
        if !self.rotation.is_finite() {
            return Err(TerrainError::NonFiniteQuery("rotation"));
        }
        distance(self.max_distance, "max_distance")?;
        unit(self.direction)
    }

    /// The box's world rotation as a matrix whose columns are its unit axes.
    pub(crate) fn basis(&self) -> Mat3 {
        Mat3::from_quat(self.rotation.normalize())
    }
}

/// Whether a sweep is a yaw-only box moving straight down: the clipping narrow phase applies.
pub(crate) fn is_vertical(basis: &Mat3, dir: Vec3) -> bool {
    dir == Vec3::NEG_Y && (basis.y_axis - Vec3::Y).length_squared() < 1e-12
}

/// A ray: an origin, a direction and a length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point, world space.
    pub origin: Vec3,
    /// Direction, world space; normalised by the query.
    pub direction: Vec3,
    /// Length of the ray, metres.
    pub max_distance: f32,
}

impl Ray {
    /// A ray from `origin` along `direction` for `max_distance` metres.
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3, max_distance: f32) -> Self {
        Self {
            origin,
            direction,
            max_distance,
        }
    }

    /// Checks every field as a [`Terrain`](super::Terrain) must before answering, and returns
    /// the unit direction.
    ///
    /// # Errors
    /// [`TerrainError`] naming a non-finite or negative field, or a zero direction.
    pub fn validated(&self) -> Result<Vec3, TerrainError> {
        finite3(self.origin, "origin")?;
        distance(self.max_distance, "max_distance")?;
        unit(self.direction)
    }
}

/// Foot boxes swept straight down at evenly spaced points of a segment (SPEC §4 step 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileQuery {
    /// Centre of the first box at the start of its sweep, world space.
    pub start: Vec3,
    /// Centre of the last box at the start of its sweep, world space.
    pub end: Vec3,
    /// Number of boxes, at most [`MAX_PROFILE_SAMPLES`]; one box sits at `start`.
    pub count: usize,
    /// Half extents of each box along its own x, y, z, metres.
    pub half_extents: Vec3,
    /// Yaw of every box about +Y, radians.
    pub yaw: f32,
    /// How far down the first box sweeps, metres.
    pub max_distance: f32,
    /// How far down the last box sweeps, metres: the reach changes evenly from box to box,
    /// so the boxes stop at a straight line (the predictor's from the swing's start to its
    /// landing, below which no ground can shape the swing). Equal to `max_distance` for one
    /// reach for all; a query of one box uses `max_distance` alone.
    pub max_distance_last: f32,
}

impl ProfileQuery {
    /// The downward sweep of box `i`.
    #[must_use]
    pub fn sweep(&self, i: usize) -> BoxSweep {
        let s = if self.count > 1 {
            i as f32 / (self.count - 1) as f32
        } else {
            0.0
        };
        BoxSweep::vertical(
            self.start.lerp(self.end, s),
            self.half_extents,
            self.yaw,
            self.max_distance + (self.max_distance_last - self.max_distance) * s,
        )
    }

    /// Checks every field as a [`Terrain`](super::Terrain) must before answering into an
    /// output of `capacity` hits.
    ///
    /// # Errors
    /// [`TerrainError`] naming a non-finite or negative field, or more boxes than `capacity`
    /// (or [`MAX_PROFILE_SAMPLES`]).
    pub fn validate(&self, capacity: usize) -> Result<(), TerrainError> {
        finite3(self.start, "start")?;
        finite3(self.end, "end")?;
        size3(self.half_extents, "half_extents")?;
        if !self.yaw.is_finite() {
            return Err(TerrainError::NonFiniteQuery("yaw"));
        }
        distance(self.max_distance, "max_distance")?;
        distance(self.max_distance_last, "max_distance_last")?;
        let capacity = capacity.min(MAX_PROFILE_SAMPLES);
        if self.count > capacity {
            return Err(TerrainError::TooManySamples {
                count: self.count,
                capacity,
            });
        }
        Ok(())
    }
}

/// A finite, non-negative size (every component).
fn size3(v: Vec3, field: &'static str) -> Result<(), TerrainError> {
    finite3(v, field)?;
    if v.min_element() < 0.0 {
        Err(TerrainError::NegativeQuery(field))
    } else {
        Ok(())
    }
}

/// A finite, non-negative distance.
fn distance(v: f32, field: &'static str) -> Result<(), TerrainError> {
    if !v.is_finite() {
        Err(TerrainError::NonFiniteQuery(field))
    } else if v < 0.0 {
        Err(TerrainError::NegativeQuery(field))
    } else {
        Ok(())
    }
}

/// A finite, non-zero direction, normalised.
fn unit(direction: Vec3) -> Result<Vec3, TerrainError> {
    finite3(direction, "direction")?;
    direction.try_normalize().ok_or(TerrainError::ZeroDirection)
}

fn finite3(v: Vec3, field: &'static str) -> Result<(), TerrainError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(TerrainError::NonFiniteQuery(field))
    }
}

/// How a sweep met the triangle it reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HitStatus {
    /// The box reached the triangle's front face from outside.
    Clear,
    /// The box already overlapped the triangle at the start (`time_of_impact` is 0): it started
    /// inside geometry, and a surface above it may be hidden (SPEC §4 step 2).
    StartInside,
    /// The box reached the triangle's back face: it is moving inside a closed volume, so the
    /// surface it should stand on lies behind the start.
    BackFace,
}

impl HitStatus {
    /// A start inside, else a back face, else a clean contact.
    pub(crate) fn of(start_inside: bool, back_face: bool) -> Self {
        if start_inside {
            Self::StartInside
        } else if back_face {
            Self::BackFace
        } else {
            Self::Clear
        }
    }

    /// Whether the hit is a clean front-face contact from outside.
    #[must_use]
    pub fn is_clear(self) -> bool {
        self == Self::Clear
    }
}

/// The first contact of a [`BoxSweep`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepHit {
    /// Distance travelled along the direction before contact, metres.
    pub time_of_impact: f32,
    /// Contact point on the terrain, world space.
    pub point: Vec3,
    /// Unit contact normal on the terrain, pointing against the motion, world space.
    pub normal: Vec3,
    /// Index of the triangle, in [`triangles`](super::TriangleTerrain::triangles) order.
    pub triangle: u32,
    /// Clean contact, start inside, or back face.
    pub status: HitStatus,
}

impl SweepHit {
    pub(crate) fn from_local(h: &LocalHit, origin: Vec3, triangle: u32) -> Self {
        let status = HitStatus::of(h.start_inside, h.back_face);
        Self {
            time_of_impact: h.toi,
            point: origin + h.point,
            normal: h.normal,
            triangle,
            status,
        }
    }

    /// The box centre at contact, for a sweep that started at `sweep`.
    #[must_use]
    pub fn center_at_impact(&self, sweep: &BoxSweep) -> Vec3 {
        sweep.center + sweep.direction.normalize_or_zero() * self.time_of_impact
    }
}

/// One box's hit in [`Terrain::profile_times`](super::Terrain::profile_times) and
/// [`Terrain::sweep_box_time`](super::Terrain::sweep_box_time): a [`SweepHit`] without its
/// contact point and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileHit {
    /// Distance moved before contact, metres (0 when the box started touching).
    pub time_of_impact: f32,
    /// The triangle touched, an index into the terrain's triangles.
    pub triangle: u32,
    /// How the box met it.
    pub status: HitStatus,
}

impl From<&SweepHit> for ProfileHit {
    fn from(h: &SweepHit) -> Self {
        Self {
            time_of_impact: h.time_of_impact,
            triangle: h.triangle,
            status: h.status,
        }
    }
}

/// The first triangle a [`Ray`] meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Distance along the ray, metres.
    pub distance: f32,
    /// Hit point, world space.
    pub point: Vec3,
    /// Unit face normal, turned to face the ray's origin, world space.
    pub normal: Vec3,
    /// Index of the triangle, in [`triangles`](super::TriangleTerrain::triangles) order.
    pub triangle: u32,
    /// Whether the ray met the triangle's back face.
    pub back_face: bool,
}
