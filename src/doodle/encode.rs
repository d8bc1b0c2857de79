//! The paper's 4-way relative-direction encoding of the doodle — up-right, down-right,
//! down-left, up-left — with hysteresis, so that a tremor near a quadrant boundary does not
//! flip the code. Counting the quarter turns of the code gives the loops of a flip. The reader
//! itself counts the pen's turns continuously (`Segment::reading`'s `loop_turns`): a quarter
//! turn's resolution put loops whose entry or exit is near vertical one loop off.

use glam::DVec2;

/// One of the four directions (in the doodle frame: x forward, h up).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// Moving right and up.
    UpRight,
    /// Moving right and down.
    DownRight,
    /// Moving left and down.
    DownLeft,
    /// Moving left and up.
    UpLeft,
}

impl Code {
    /// Position on the clockwise cycle UR → DR → DL → UL.
    fn cw_index(self) -> i32 {
        match self {
            Code::UpRight => 0,
            Code::DownRight => 1,
            Code::DownLeft => 2,
            Code::UpLeft => 3,
        }
    }

    fn from_angle(a: f64) -> Code {
        // a in (-π, π], counterclockwise from +x (h up).
        use std::f64::consts::FRAC_PI_2;
        if (0.0..FRAC_PI_2).contains(&a) {
            Code::UpRight
        } else if a >= FRAC_PI_2 {
            Code::UpLeft
        } else if a < -FRAC_PI_2 {
            Code::DownLeft
        } else {
            Code::DownRight
        }
    }

    /// The code's central angle.
    fn centre(self) -> f64 {
        use std::f64::consts::FRAC_PI_4;
        match self {
            Code::UpRight => FRAC_PI_4,
            Code::UpLeft => 3.0 * FRAC_PI_4,
            Code::DownLeft => -3.0 * FRAC_PI_4,
            Code::DownRight => -FRAC_PI_4,
        }
    }
}

/// Encodes tangent directions into codes with hysteresis and counts quarter turns.
#[derive(Clone, Debug)]
pub struct Encoder {
    hysteresis: f64,
    current: Option<Code>,
    /// Net quarter turns, clockwise positive.
    quarters: i32,
}

impl Encoder {
    /// An encoder that changes code only when the direction is `hysteresis` radians past a
    /// quadrant boundary.
    #[must_use]
    pub fn new(hysteresis: f64) -> Self {
        Self { hysteresis, current: None, quarters: 0 }
    }

    /// Feeds one tangent direction; returns the code after it.
    pub fn push(&mut self, dir: DVec2) -> Option<Code> {
        if dir.length_squared() == 0.0 {
            return self.current;
        }
        let a = dir.y.atan2(dir.x);
        let Some(cur) = self.current else {
            self.current = Some(Code::from_angle(a));
            return self.current;
        };
        // Angular distance from the current code's centre: switch only past 45° + hysteresis.
        let mut d = a - cur.centre();
        while d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        while d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        if d.abs() > std::f64::consts::FRAC_PI_4 + self.hysteresis {
            let next = Code::from_angle(a);
            let step = (next.cw_index() - cur.cw_index()).rem_euclid(4);
            // Clockwise is a negative angle change (h up); a jump across two quadrants takes the
            // sense of the angle change.
            self.quarters += match step {
                1 => 1,
                3 => -1,
                2 => {
                    if d < 0.0 {
                        2
                    } else {
                        -2
                    }
                }
                _ => 0,
            };
            self.current = Some(next);
        }
        self.current
    }

    /// Net quarter turns so far, clockwise positive.
    #[must_use]
    pub fn quarters(&self) -> i32 {
        self.quarters
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(angles_deg: &[f64]) -> i32 {
        let mut e = Encoder::new(0.2);
        for a in angles_deg {
            let r = a.to_radians();
            e.push(DVec2::new(r.cos(), r.sin()));
        }
        e.quarters()
    }

    #[test]
    fn arcs_and_loops() {
        // A forward arc: up-right to down-right, one clockwise quarter.
        assert_eq!(run(&[60.0, 30.0, 0.0, -30.0, -60.0]), 1);
        // A backward arc: up-left to down-left.
        assert_eq!(run(&[120.0, 150.0, 180.0, 210.0, 240.0]), -1);
        // A clockwise loop on a forward arc: five quarters.
        let cw: Vec<f64> = (0..=45).map(|k| 60.0 - 10.0 * k as f64).collect();
        assert_eq!(run(&cw), 5);
        let ccw: Vec<f64> = (0..=27).map(|k| 60.0 + 10.0 * k as f64).collect();
        assert_eq!(run(&ccw), -3);
    }

    #[test]
    fn tremor_at_a_boundary_does_not_flip() {
        let wobble: Vec<f64> = (0..100).map(|k| if k % 2 == 0 { 2.0 } else { -2.0 }).collect();
        assert_eq!(run(&wobble), 0);
    }
}
