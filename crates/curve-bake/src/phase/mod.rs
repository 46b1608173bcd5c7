//! Foot phases detected from the motion: when each foot lifts and lands.
//!
//! A foot is **planted** in a frame when its heel (ankle joint) or its toe is low and slow:
//! within `height` metres of that joint's lowest height over the take and moving slower than
//! `speed` m/s horizontally (world space). Short flickers are cleaned up: gaps in a contact
//! shorter than `min_gap` seconds are closed, then swings shorter than `min_swing` seconds are
//! dropped. A swing is a maximal run of frames with no contact that starts and ends inside the
//! take, so a non-looping take gets every step it contains.

use glam::Vec3;

/// Detection thresholds; the defaults suit human walks and runs captured at 30 fps and more.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactThresholds {
    /// Height above the joint's lowest height that still counts as on the ground, metres.
    pub height: f32,
    /// Horizontal speed below which a low joint counts as planted, m/s.
    pub speed: f32,
    /// Contact gaps shorter than this are closed, seconds.
    pub min_gap: f32,
    /// Swings shorter than this are ignored, seconds.
    pub min_swing: f32,
}

impl Default for ContactThresholds {
    fn default() -> Self {
        Self {
            height: 0.05,
            speed: 0.7,
            min_gap: 0.07,
            min_swing: 0.12,
        }
    }
}

/// One detected swing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectedSwing {
    /// Lift-off time, seconds.
    pub lift_off: f32,
    /// Landing time, seconds.
    pub landing: f32,
}

/// What detection found, per foot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseReport {
    /// Swings per foot, in time order.
    pub swings: Vec<Vec<DetectedSwing>>,
}

/// Contact flags of one foot from its ankle and toe world positions, `dt` seconds apart. Speeds
/// are measured against `ground`, the horizontal velocity of planted feet (zero for a take
/// with root motion; the backward slide of the stance feet for an in-place loop).
#[must_use]
pub fn contacts(
    ankle: &[Vec3],
    toe: &[Vec3],
    dt: f32,
    ground: Vec3,
    t: &ContactThresholds,
) -> Vec<bool> {
    let low = |p: &[Vec3]| p.iter().map(|v| v.y).fold(f32::INFINITY, f32::min);
    let (la, lt) = (low(ankle), low(toe));
    let speed = |p: &[Vec3], i: usize| {
        let (a, b) = if i == 0 {
            (p[0], p[1.min(p.len() - 1)])
        } else {
            (p[i - 1], p[i])
        };
        (Vec3::new(b.x - a.x, 0.0, b.z - a.z) / dt - Vec3::new(ground.x, 0.0, ground.z)).length()
    };
    let mut c: Vec<bool> = (0..ankle.len())
        .map(|i| {
            let heel = ankle[i].y - la < t.height && speed(ankle, i) < t.speed;
            let ball = toe[i].y - lt < t.height && speed(toe, i) < t.speed;
            heel || ball
        })
        .collect();
    // Close short gaps in a contact.
    let gap = (t.min_gap / dt).round() as usize;
    let mut i = 0;
    while i < c.len() {
        if !c[i] {
            let start = i;
            while i < c.len() && !c[i] {
                i += 1;
            }
            if start > 0 && i < c.len() && i - start <= gap {
                c[start..i].fill(true);
            }
        } else {
            i += 1;
        }
    }
    c
}

/// Contact flags of one foot of an in-place loop, whose stance feet slide back at `ground`
/// (horizontal velocity). With hysteresis: a contact begins when the heel or toe comes within
/// `touch` of its lowest height while the foot no longer moves forward against the slide (its
/// velocity along the travel direction, `−ground`, under a quarter of the slide's speed), and
/// lasts while the foot keeps not moving forward and stays within `band`. Stylised loops slide
/// their stance feet unevenly and let the heel rise long before toe-off, where one height and
/// speed threshold would cut the stance short. Falls back to height alone (`touch`) when the loop
/// does not slide (an idle). The last sample repeats the first.
#[must_use]
pub fn loop_contacts(
    ankle: &[Vec3],
    toe: &[Vec3],
    dt: f32,
    ground: Vec3,
    touch: f32,
    band: f32,
) -> Vec<bool> {
    let low = |p: &[Vec3]| p.iter().map(|v| v.y).fold(f32::INFINITY, f32::min);
    let (la, lt) = (low(ankle), low(toe));
    let flat = Vec3::new(ground.x, 0.0, ground.z);
    let speed = flat.length();
    let dir = -flat / speed.max(1e-6);
    let n = ankle.len();
    let within = |i: usize, h: f32| ankle[i].y - la < h || toe[i].y - lt < h;
    if speed < 1e-3 || n < 3 {
        return (0..n).map(|i| within(i, touch)).collect();
    }
    let still = |i: usize| {
        // Central difference across the loop seam (sample n − 1 repeats sample 0).
        let prev = if i == 0 { ankle[n - 2] } else { ankle[i - 1] };
        let next = if i + 1 == n { ankle[1] } else { ankle[i + 1] };
        ((next - prev) / (2.0 * dt)).dot(dir) < 0.25 * speed
    };
    // Two passes round the loop so the state at the seam is settled.
    let mut out = vec![false; n];
    let mut planted = false;
    for k in 0..2 * n {
        let i = k % n;
        planted = if planted {
            still(i) && within(i, band)
        } else {
            still(i) && within(i, touch)
        };
        if k >= n {
            out[i] = planted;
        }
    }
    out
}

/// Swings (lift-off and landing times) from contact flags; only swings that start and end
/// inside the take and last at least `min_swing`.
#[must_use]
pub fn swings(contact: &[bool], dt: f32, min_swing: f32) -> Vec<DetectedSwing> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < contact.len() {
        if contact[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < contact.len() && !contact[i] {
            i += 1;
        }
        if start > 0 && i < contact.len() {
            // Lift-off at the last planted frame, landing at the first planted one.
            let s = DetectedSwing {
                lift_off: (start - 1) as f32 * dt,
                landing: i as f32 * dt,
            };
            if s.landing - s.lift_off >= min_swing {
                out.push(s);
            }
        }
    }
    out
}

/// A take's swings: [`swings`], and the swings the take's ends cut, where the foot moves at
/// least `min_travel` metres along the ground in them (`ankle`: its world positions): a foot
/// in the air at the first sample swings from the take's start to its first contact, and a
/// foot that lifts and has not come down by the last sample swings to the take's end. A foot
/// is then not taken for planted while the take steps with it; one that only stands a little
/// higher than it ever does when walking is.
#[must_use]
pub fn take_swings(
    contact: &[bool],
    ankle: &[Vec3],
    dt: f32,
    min_swing: f32,
    min_travel: f32,
) -> Vec<DetectedSwing> {
    let n = contact.len().min(ankle.len());
    let contact = &contact[..n];
    let mut out = swings(contact, dt, min_swing);
    let moves = |a: usize, b: usize| {
        let d = ankle[b] - ankle[a];
        Vec3::new(d.x, 0.0, d.z).length() >= min_travel
    };
    let Some(first) = contact.iter().position(|&c| c) else {
        // Never planted: one swing over the whole take.
        if n > 1 && moves(0, n - 1) {
            out.push(DetectedSwing {
                lift_off: 0.0,
                landing: (n - 1) as f32 * dt,
            });
        }
        return out;
    };
    if first > 0 && moves(0, first) {
        out.insert(
            0,
            DetectedSwing {
                lift_off: 0.0,
                landing: first as f32 * dt,
            },
        );
    }
    let last = contact.iter().rposition(|&c| c).unwrap_or(first);
    if last + 1 < n && moves(last, n - 1) {
        out.push(DetectedSwing {
            lift_off: last as f32 * dt,
            landing: (n - 1) as f32 * dt,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_takes_ends_cut_swings_that_count() {
        // In the air at the start, a whole swing, then lifted at the end.
        let c = [
            false, false, true, true, false, false, false, true, true, false, false,
        ];
        let ankle: Vec<Vec3> = (0..c.len()).map(|i| Vec3::Z * (0.1 * i as f32)).collect();
        let s = take_swings(&c, &ankle, 0.1, 0.1, 0.05);
        let spans: Vec<(f32, f32)> = s.iter().map(|s| (s.lift_off, s.landing)).collect();
        assert_eq!(spans.len(), 3, "{spans:?}");
        assert!((spans[0].0 - 0.0).abs() < 1e-6 && (spans[0].1 - 0.2).abs() < 1e-6);
        assert!((spans[1].0 - 0.3).abs() < 1e-6 && (spans[1].1 - 0.7).abs() < 1e-6);
        assert!((spans[2].0 - 0.8).abs() < 1e-6 && (spans[2].1 - 1.0).abs() < 1e-6);
        // A foot that stands still through the cut ends is planted there.
        let still = vec![Vec3::ZERO; c.len()];
        assert_eq!(take_swings(&c, &still, 0.1, 0.1, 0.05).len(), 1);
    }

    #[test]
    fn swings_between_contacts_only() {
        let c = [true, true, false, false, false, true, true, false, false];
        let s = swings(&c, 0.1, 0.1);
        assert_eq!(s.len(), 1);
        assert!((s[0].lift_off - 0.1).abs() < 1e-6 && (s[0].landing - 0.5).abs() < 1e-6);
    }
}
