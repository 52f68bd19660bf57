//! Screws (Plücker lines and twists) and their Lie algebra: Appendix A, Eqs. (A1)-(A2).
//!
//! A revolute joint has the screw `T = (ω; v) = (ω; r × ω)`: `ω` the unit axis direction and `r`
//! any point of the axis line (metres). A twist (the instantaneous screw of a link, Eq. (A1)) has
//! the same six components: `ω` the angular velocity (rad/s) and `v` the velocity of the body
//! point momentarily at the origin (m/s). The Lie product `×` of Eq. (A2) is the spatial cross
//! product: `Ṫᵢ = T_Cᵢ × Tᵢ` moves a joint line with the twist of the link that carries it.
//!
//! Everything here is plain `f64` on the stack: these are the building blocks of the series
//! expansion's hot loop.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// Two unit axis directions are parallel (or anti-parallel) to rounding when the length of
/// their cross product, the sine of the angle between them, is below this (dimensionless): then
/// [`line_distance`] measures the distance between parallel lines, and the maneuver's
/// `align_virtual_wrist` finds the direction ω6 × ω5 undefined and leaves the virtual wrist as
/// it is. The value is empirical.
pub(crate) const PARALLEL_SINE: f64 = 1e-12;

/// [`closest_points`] takes two lines as parallel when `|a|²|b|² − (a·b)²` of their directions
/// `a`, `b` (that is `|a × b|²`, the squared sine of their angle for unit directions) is below
/// this (dimensionless; a sine below 1e-7). The value is empirical.
const PARALLEL_SINE_SQUARED: f64 = 1e-14;

/// A screw `(ω; v)`; see the module documentation for the units of each kind of screw.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Screw {
    /// Direction (unit for a joint line) or angular velocity, rad/s.
    pub w: Vector3<f64>,
    /// Moment `r × ω` of a line, or velocity of the point at the origin, m/s.
    pub v: Vector3<f64>,
}

impl Screw {
    /// The zero screw.
    pub const ZERO: Screw = Screw {
        w: Vector3::new(0.0, 0.0, 0.0),
        v: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A screw from its two parts.
    pub fn new(w: Vector3<f64>, v: Vector3<f64>) -> Self {
        Screw { w, v }
    }

    /// The Plücker line through `point` (m) along `direction` (normalised here).
    ///
    /// The direction must be nonzero; callers validate user input before this point.
    pub fn line(point: &Point3<f64>, direction: &Vector3<f64>) -> Self {
        let w = direction.normalize();
        Screw {
            w,
            v: point.coords.cross(&w),
        }
    }

    /// The velocity of the point at `p` (m) under this screw taken as a twist: `v + ω × p` (m/s
    /// per unit of the twist's rate). For a unit joint line it is the point's velocity per
    /// radian of the joint; for a prismatic joint (`ω = 0`, `v` the unit direction) per metre.
    pub fn point_velocity(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(&p.coords)
    }

    /// The point of a line closest to the origin, `ω × v / |ω|²` (m).
    pub fn point_on_line(&self) -> Point3<f64> {
        Point3::from(self.w.cross(&self.v) / self.w.norm_squared())
    }

    /// The Lie product of Eq. (A2): `(ω₁; v₁) × (ω₂; v₂) = (ω₁ × ω₂; ω₁ × v₂ + v₁ × ω₂)`.
    #[inline]
    pub fn lie(&self, other: &Screw) -> Screw {
        Screw {
            w: self.w.cross(&other.w),
            v: self.w.cross(&other.v) + self.v.cross(&other.w),
        }
    }

    /// The screw seen after the rigid displacement `x` (the adjoint action `Ad(x)`).
    #[inline]
    pub fn transformed(&self, x: &Isometry3<f64>) -> Screw {
        let w = x.rotation * self.w;
        Screw {
            w,
            v: x.translation.vector.cross(&w) + x.rotation * self.v,
        }
    }

    /// The rigid displacement of a rotation by `angle` (rad) about this screw taken as a unit
    /// line (the exponential of a revolute joint).
    pub fn exp_line(&self, angle: f64) -> Isometry3<f64> {
        let rotation = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(self.w), angle);
        let r = self.point_on_line().coords;
        let t = r - rotation * r;
        Isometry3::from_parts(Translation3::from(t), rotation)
    }

    /// A prismatic joint's screw `(0; d)`: translation along the unit direction `d`.
    pub fn prismatic(direction: &Vector3<f64>) -> Self {
        Screw {
            w: Vector3::zeros(),
            v: direction.normalize(),
        }
    }

    /// Whether this is a prismatic screw (`ω = 0`).
    pub fn is_prismatic(&self) -> bool {
        self.w == Vector3::zeros()
    }

    /// The displacement of the joint with this screw turned by `amount`: a rotation by `amount`
    /// (rad) about the line ([`Screw::exp_line`]), or for a prismatic screw `(0; d)` a
    /// translation by `amount·d` (m).
    pub fn exp(&self, amount: f64) -> Isometry3<f64> {
        if self.is_prismatic() {
            Isometry3::from_parts(
                Translation3::from(self.v * amount),
                UnitQuaternion::identity(),
            )
        } else {
            self.exp_line(amount)
        }
    }

    /// The six components `(ω; v)` as one column.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.w.x, self.w.y, self.w.z, self.v.x, self.v.y, self.v.z)
    }

    /// A screw from six components `(ω; v)`.
    pub fn from_vector(c: &Vector6<f64>) -> Self {
        Screw {
            w: Vector3::new(c[0], c[1], c[2]),
            v: Vector3::new(c[3], c[4], c[5]),
        }
    }

    /// The largest absolute component.
    pub fn max_abs(&self) -> f64 {
        self.w.amax().max(self.v.amax())
    }
}

impl Add for Screw {
    type Output = Screw;
    #[inline]
    fn add(self, o: Screw) -> Screw {
        Screw::new(self.w + o.w, self.v + o.v)
    }
}
impl Sub for Screw {
    type Output = Screw;
    #[inline]
    fn sub(self, o: Screw) -> Screw {
        Screw::new(self.w - o.w, self.v - o.v)
    }
}
impl Neg for Screw {
    type Output = Screw;
    #[inline]
    fn neg(self) -> Screw {
        Screw::new(-self.w, -self.v)
    }
}
impl Mul<f64> for Screw {
    type Output = Screw;
    #[inline]
    fn mul(self, s: f64) -> Screw {
        Screw::new(self.w * s, self.v * s)
    }
}
impl AddAssign for Screw {
    #[inline]
    fn add_assign(&mut self, o: Screw) {
        self.w += o.w;
        self.v += o.v;
    }
}
impl SubAssign for Screw {
    #[inline]
    fn sub_assign(&mut self, o: Screw) {
        self.w -= o.w;
        self.v -= o.v;
    }
}

/// Distance between two lines (m); for parallel lines, the distance between them.
pub fn line_distance(a: &Screw, b: &Screw) -> f64 {
    let pa = a.point_on_line();
    let pb = b.point_on_line();
    let n = a.w.cross(&b.w);
    let d = pb - pa;
    if n.norm() < PARALLEL_SINE {
        (d - a.w * d.dot(&a.w)).norm()
    } else {
        d.dot(&n).abs() / n.norm()
    }
}

/// The feet of the common perpendicular of two non-parallel lines: the point of `a` closest to
/// `b` and the point of `b` closest to `a` (m). `None` when the lines are parallel.
pub(crate) fn closest_points(a: &Screw, b: &Screw) -> Option<(Point3<f64>, Point3<f64>)> {
    let pa = a.point_on_line();
    let pb = b.point_on_line();
    let (u, w) = (a.w, b.w);
    let r = pa - pb;
    let (uu, uw, ww) = (u.dot(&u), u.dot(&w), w.dot(&w));
    let den = uu * ww - uw * uw;
    if den.abs() < PARALLEL_SINE_SQUARED {
        return None;
    }
    let (ur, wr) = (u.dot(&r), w.dot(&r));
    let s = (uw * wr - ww * ur) / den;
    let t = (uu * wr - uw * ur) / den;
    Some((pa + u * s, pb + w * t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn random_line(seed: &mut u64) -> Screw {
        let p = Point3::new(pseudo(seed), pseudo(seed), pseudo(seed));
        let d = Vector3::new(pseudo(seed), pseudo(seed), pseudo(seed));
        Screw::line(&p, &d)
    }

    #[test]
    fn lie_product_is_the_derivative_of_a_moving_line() {
        // A line moved by exp(t·twist) changes at rate twist × line (Eq. (A2)).
        let mut seed = 7;
        for _ in 0..20 {
            let line = random_line(&mut seed);
            let axis = random_line(&mut seed);
            let rate = pseudo(&mut seed);
            let h = 1e-6;
            let plus = line.transformed(&axis.exp_line(rate * h));
            let minus = line.transformed(&axis.exp_line(-rate * h));
            let fd = (plus - minus) * (0.5 / h);
            let analytic = (axis * rate).lie(&line);
            assert!((fd - analytic).max_abs() < 1e-8, "{fd:?} vs {analytic:?}");
        }
    }

    #[test]
    fn point_velocity_of_a_rotation_and_of_a_translation() {
        // a rotation: the derivative of exp(t·line)·p at t = 0, by central differences
        let mut seed = 5;
        for _ in 0..10 {
            let axis = random_line(&mut seed);
            let p = Point3::new(pseudo(&mut seed), pseudo(&mut seed), pseudo(&mut seed));
            let h = 1e-6;
            let fd = (axis.exp_line(h) * p - axis.exp_line(-h) * p) / (2.0 * h);
            assert!((fd - axis.point_velocity(&p)).norm() < 1e-9);
            // its magnitude is the distance from the axis
            let r = p - axis.point_on_line();
            let dist = (r - axis.w * r.dot(&axis.w)).norm();
            assert!((axis.point_velocity(&p).norm() - dist).abs() < 1e-12);
        }
        // a prismatic screw (ω = 0, v the unit direction): every point moves along v
        let slide = Screw::new(Vector3::zeros(), Vector3::new(0.6, 0.0, 0.8));
        for p in [Point3::origin(), Point3::new(3.0, -2.0, 5.0)] {
            assert_eq!(slide.point_velocity(&p), Vector3::new(0.6, 0.0, 0.8));
        }
    }

    #[test]
    fn exp_line_keeps_its_axis_fixed() {
        let mut seed = 11;
        for _ in 0..10 {
            let axis = random_line(&mut seed);
            let x = axis.exp_line(0.7);
            let p = axis.point_on_line() + axis.w * 0.3;
            assert!((x * p - p).norm() < 1e-14);
            assert!((axis.transformed(&x) - axis).max_abs() < 1e-14);
        }
    }

    #[test]
    fn line_distance_of_skew_and_parallel_lines() {
        let a = Screw::line(&Point3::origin(), &Vector3::x());
        let b = Screw::line(&Point3::new(0.0, 0.0, 2.0), &Vector3::y());
        assert!((line_distance(&a, &b) - 2.0).abs() < 1e-15);
        let c = Screw::line(&Point3::new(5.0, 3.0, 4.0), &Vector3::x());
        assert!((line_distance(&a, &c) - 5.0).abs() < 1e-14);
        let (pa, pb) = closest_points(&a, &b).unwrap();
        assert!((pa - Point3::origin()).norm() < 1e-15);
        assert!((pb - Point3::new(0.0, 0.0, 2.0)).norm() < 1e-15);
    }
}
