//! Analytic two-bone IK in the sagittal plane: hip, knee, ankle.

use glam::DVec2;

/// Where the knee goes for a hip at `hip`, an ankle wanted at `target`, bone lengths `thigh`
/// and `shin`, the knee bending toward `bend` (a side of the hip–ankle line). The ankle is
/// moved onto the reachable range when the target is too far or too near, so bone lengths
/// never change. Returns (knee, ankle reached).
///
/// A target nearer the hip than `|thigh − shin|` folds the leg flat. Putting the folded ankle
/// along the hip→target line would turn the whole leg half a turn as the target passes
/// through the hip (a fuzzed figure did that in one frame), so inside that disc the fold
/// turns from the target's direction at its rim to the knee pointing along `bend` at the hip.
/// No direction can be continuous over the whole disc; this one jumps only where the target
/// lies on the knee's own side of the hip, which feet seldom reach.
#[must_use]
pub fn two_bone(hip: DVec2, target: DVec2, thigh: f64, shin: f64, bend: DVec2) -> (DVec2, DVec2) {
    let to = target - hip;
    let d0 = to.length();
    let lo = (thigh - shin).abs() + 1e-9;
    let hi = thigh + shin - 1e-9;
    let dir = if d0 >= lo { to / d0 } else { folded_direction(to, lo, thigh >= shin, bend) };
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

/// The direction of a leg folded flat (the ankle `lo` from the hip) for a target `to` from
/// the hip inside that distance: the target's own direction at the rim, turning to the fold
/// whose knee points along `bend` as the target nears the hip (`knee_out`: the thigh is the
/// longer bone, so the ankle lies on the knee's side; else opposite it).
fn folded_direction(to: DVec2, lo: f64, knee_out: bool, bend: DVec2) -> DVec2 {
    let b = bend.try_normalize().unwrap_or(DVec2::X);
    let fold = if knee_out { b } else { -b };
    let d0 = to.length();
    if d0 <= 1e-12 {
        return fold;
    }
    // The turn from the fold to the target, half a turn counted one way only, so a target on
    // the line beyond the fold does not flicker between the two ways round.
    let mut turn = fold.angle_to(to / d0);
    if turn < -std::f64::consts::PI + 1e-6 {
        turn = std::f64::consts::PI;
    }
    DVec2::from_angle(turn * (d0 / lo)).rotate(fold)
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
    fn a_target_passing_through_the_hip_does_not_turn_the_folded_leg_over() {
        // A thigh shorter than the shin, as in the fuzzed figure: the leg folds within
        // 4.866 of the hip. The target rises straight through the hip in small steps.
        let (thigh, shin) = (10.166, 15.032);
        let hip = DVec2::new(3.0, 7.0);
        let mut last: Option<(DVec2, DVec2)> = None;
        for k in -60..=60 {
            let target = hip + DVec2::new(0.0, f64::from(k) * 0.1);
            let (knee, ankle) = two_bone(hip, target, thigh, shin, DVec2::X);
            assert_approx_eq!(knee.distance(hip), thigh, 1e-9);
            assert_approx_eq!(knee.distance(ankle), shin, 1e-6);
            if let Some((knee0, ankle0)) = last {
                let turn = (knee0 - hip).angle_to(knee - hip).abs();
                assert!(turn < 0.2, "the thigh turns {turn} rad between targets at step {k}");
                assert!(ankle0.distance(ankle) < 1.0, "the ankle jumps at step {k}");
            }
            last = Some((knee, ankle));
        }
        // At the hip itself the knee points along the bend, for either longer bone.
        let (knee, _) = two_bone(hip, hip, thigh, shin, DVec2::X);
        assert!(knee.x - hip.x > thigh * 0.999);
        let (knee, ankle) = two_bone(hip, hip, shin, thigh, DVec2::X);
        assert!(knee.x - hip.x > shin * 0.999 && ankle.x > hip.x);
    }

    #[test]
    fn outside_the_fold_the_ankle_goes_where_the_target_points() {
        let hip = DVec2::ZERO;
        for target in [DVec2::new(0.0, -5.0), DVec2::new(4.9, 0.5), DVec2::new(-3.0, 4.0)] {
            let (_, ankle) = two_bone(hip, target, 10.166, 15.032, DVec2::X);
            assert!(ankle.distance(target) < 1e-6, "reaches {target}");
        }
    }

    #[test]
    fn too_far_stretches_straight() {
        let (knee, ankle) = two_bone(DVec2::ZERO, DVec2::new(0.0, -500.0), 50.0, 45.0, DVec2::X);
        assert_approx_eq!(ankle.y, -95.0, 1e-6);
        assert_approx_eq!(knee.y, -50.0, 1e-3);
    }
}
