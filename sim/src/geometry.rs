//! Plane geometry in metres and radians: points, poses and angles.
//!
//! The world frame has x to the east and y to the north; headings and
//! bearings are counter-clockwise, so a positive bearing is to the left.

use nalgebra::{Point2, Vector2};

/// A point of the floor, in metres.
pub type Point = Point2<f64>;
/// A displacement, in metres.
pub type Vec2 = Vector2<f64>;

/// Where a robot is and which way it faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub position: Point,
    /// Heading in radians, counter-clockwise from the x axis, in (-π, π].
    pub heading: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Pose {
            position: Point::new(x, y),
            heading: wrap(heading),
        }
    }

    /// Range (m) and bearing (rad, in (-π, π], positive to the left) of `p`
    /// seen from this pose.
    pub fn range_bearing(&self, p: Point) -> (f64, f64) {
        let d = p - self.position;
        (d.norm(), wrap(d.y.atan2(d.x) - self.heading))
    }

    /// The unit vector this pose faces.
    pub fn forward(&self) -> Vec2 {
        Vec2::new(self.heading.cos(), self.heading.sin())
    }
}

/// `a` wrapped into (-π, π].
pub fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn angles_wrap_into_the_half_open_circle() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-PI) - PI).abs() < 1e-12);
        assert!((wrap(-FRAC_PI_2) + FRAC_PI_2).abs() < 1e-12);
        assert_eq!(wrap(0.25), 0.25);
    }

    #[test]
    fn bearing_is_positive_to_the_left() {
        let pose = Pose::new(1.0, 1.0, FRAC_PI_2); // facing north
        let (r, b) = pose.range_bearing(Point::new(0.0, 1.0)); // due west: on the left
        assert!((r - 1.0).abs() < 1e-12);
        assert!((b - FRAC_PI_2).abs() < 1e-12);
        let (_, b) = pose.range_bearing(Point::new(2.0, 2.0));
        assert!((b + PI / 4.0).abs() < 1e-12);
    }
}
