//! Analytic two-bone IK in the sagittal plane: hip, knee, ankle.

use glam::DVec2;

/// Where the knee goes for a hip at `hip`, an ankle wanted at `target`, bone lengths `thigh`
/// and `shin`, the knee bending toward `bend` (a side of the hip–ankle line). The ankle is
/// moved onto the reachable range when the target is too far or too near, so bone lengths
/// never change. Returns (knee, ankle reached).
#[must_use]
pub fn two_bone(hip: DVec2, target: DVec2, thigh: f64, shin: f64, bend: DVec2) -> (DVec2, DVec2) {
    let to = target - hip;
    let d0 = to.length();
    let dir = if d0 > 1e-12 { to / d0 } else { DVec2::NEG_Y };
    let lo = (thigh - shin).abs() + 1e-9;
    let hi = thigh + shin - 1e-9;
    // Never `clamp`: for bones shorter than the margins `lo > hi`, and clamp would panic.
    let d = d0.min(hi).max(lo);
    let ankle = hip + dir * d;
    // Law of cosines: distance from the hip along the line to the knee's foot, and height off it.
    let a = (thigh * thigh - shin * shin + d * d) / (2.0 * d);
    let h = (thigh * thigh - a * a).max(0.0).sqrt();
    let mut side = dir.perp();
    if side.dot(bend) < 0.0 {
        side = -side;
    }
    (hip + dir * a + side * h, ankle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

    #[test]
    fn reaches_and_keeps_lengths() {
        let hip = DVec2::new(0.0, 100.0);
        for target in [DVec2::new(10.0, 20.0), DVec2::new(-30.0, 40.0), DVec2::new(50.0, 60.0)] {
            let (knee, ankle) = two_bone(hip, target, 50.0, 45.0, DVec2::X);
            assert!(ankle.distance(target) < 1e-6, "reaches {target}");
            assert_approx_eq!(knee.distance(hip), 50.0, 1e-9);
            assert_approx_eq!(knee.distance(ankle), 45.0, 1e-9);
            // The knee is on the forward side.
            assert!(
                (knee - hip).perp_dot(ankle - hip) * DVec2::X.perp_dot(ankle - hip) >= -1e-9
                    || knee.x >= hip.x.min(ankle.x)
            );
        }
    }

    #[test]
    fn too_far_stretches_straight() {
        let (knee, ankle) = two_bone(DVec2::ZERO, DVec2::new(0.0, -500.0), 50.0, 45.0, DVec2::X);
        assert_approx_eq!(ankle.y, -95.0, 1e-6);
        assert_approx_eq!(knee.y, -50.0, 1e-3);
    }
}
