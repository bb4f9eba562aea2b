//! Shadows of straight occluder edges on the floor, in exact rational arithmetic (thesis 3.20,
//! lines 3950-4003: the "focal points" of a non-parallel occluder).
//!
//! A point light `s` (height `s_z`) casts the point `P` (height `p_z < s_z`) onto the floor
//! `z = 0` at `s + (P - s) s_z / (s_z - p_z)`. The shadow of the straight edge through `P0`,
//! `P1` is the line through the two cast points: it is the floor's intersection with the plane
//! through `s` and the edge, so it contains the point where the edge's line meets the floor,
//! `F = P0 + (P1 - P0) p0_z / (p0_z - p1_z)`, whatever `s` is. When the edge is parallel to the
//! floor (`p0_z = p1_z`) there is no such point and every shadow is parallel to the edge.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::Zero;

/// A point in space with rational coordinates (`z` is the height above the floor).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Point3 {
    /// Coordinates.
    pub x: BigRational,
    /// Coordinates.
    pub y: BigRational,
    /// Height.
    pub z: BigRational,
}

/// A point of the floor.
pub type Point2 = (BigRational, BigRational);

impl Point3 {
    /// The point `(x, y, z) / d`.
    pub fn from_ints(x: i64, y: i64, z: i64, d: i64) -> Point3 {
        let r = |v: i64| BigRational::new(BigInt::from(v), BigInt::from(d));
        Point3 {
            x: r(x),
            y: r(y),
            z: r(z),
        }
    }
}

/// Why a shadow cannot be cast.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShadowError {
    /// The light is not above the point, so the ray through it never reaches the floor.
    #[error("the light (height {light}) must be strictly above the occluder point (height {point})")]
    LightNotAbove {
        /// The light's height (exact, as text).
        light: String,
        /// The point's height (exact, as text).
        point: String,
    },
    /// The edge's two points coincide.
    #[error("an edge needs two distinct points")]
    Degenerate,
}

/// Where the light `s` casts the point `p` on the floor.
pub fn cast(s: &Point3, p: &Point3) -> Result<Point2, ShadowError> {
    if s.z <= p.z {
        return Err(ShadowError::LightNotAbove {
            light: s.z.to_string(),
            point: p.z.to_string(),
        });
    }
    let t = &s.z / (&s.z - &p.z);
    Ok((&s.x + (&p.x - &s.x) * &t, &s.y + (&p.y - &s.y) * &t))
}

/// The focal point of the edge through `p0`, `p1`: where its line meets the floor, or `None`
/// when the edge is parallel to the floor.
pub fn focal_point(p0: &Point3, p1: &Point3) -> Result<Option<Point2>, ShadowError> {
    if p0 == p1 {
        return Err(ShadowError::Degenerate);
    }
    if p0.z == p1.z {
        return Ok(None);
    }
    let t = &p0.z / (&p0.z - &p1.z);
    Ok(Some((&p0.x + (&p1.x - &p0.x) * &t, &p0.y + (&p1.y - &p0.y) * &t)))
}

/// `(b - a) x (c - a)` of three floor points: zero exactly when they are collinear.
pub fn cross(a: &Point2, b: &Point2, c: &Point2) -> BigRational {
    (&b.0 - &a.0) * (&c.1 - &a.1) - (&b.1 - &a.1) * (&c.0 - &a.0)
}

/// What the shadows of one edge under several lights do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EdgeShadows {
    /// Lights used.
    pub lights: usize,
    /// Shadows whose line passes exactly through the focal point (non-parallel edge), or is
    /// exactly parallel to the edge (parallel edge).
    pub through_focal: usize,
    /// Whether the edge is parallel to the floor.
    pub parallel: bool,
}

/// Cast the edge `p0 p1` under every light and count the shadow lines that pass through its
/// focal point (or, for an edge parallel to the floor, run parallel to it). Exact.
pub fn edge_shadows(p0: &Point3, p1: &Point3, lights: &[Point3]) -> Result<EdgeShadows, ShadowError> {
    let f = focal_point(p0, p1)?;
    let mut through = 0;
    for s in lights {
        let (a, b) = (cast(s, p0)?, cast(s, p1)?);
        let ok = match &f {
            Some(f) => cross(&a, &b, f).is_zero(),
            None => {
                let dir = (&p1.x - &p0.x, &p1.y - &p0.y);
                let zero = (BigRational::zero(), BigRational::zero());
                cross(&zero, &(&b.0 - &a.0, &b.1 - &a.1), &dir).is_zero()
            }
        };
        through += ok as usize;
    }
    Ok(EdgeShadows {
        lights: lights.len(),
        through_focal: through,
        parallel: f.is_none(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(v: i64) -> BigRational {
        BigRational::from_integer(BigInt::from(v))
    }

    #[test]
    fn a_vertical_edge_focuses_where_it_meets_the_floor() {
        let (p0, p1) = (Point3::from_ints(2, 3, 1, 1), Point3::from_ints(2, 3, 5, 1));
        assert_eq!(focal_point(&p0, &p1).unwrap(), Some((q(2), q(3))));
        let lights: Vec<Point3> = (0..5).map(|k| Point3::from_ints(k * 7 - 9, 11 - k, 9 + k, 1)).collect();
        let e = edge_shadows(&p0, &p1, &lights).unwrap();
        assert_eq!((e.through_focal, e.parallel), (5, false));
    }

    #[test]
    fn casting_by_hand_and_a_wrong_focal_point_is_caught() {
        // Light (0, 0, 4), point (1, 0, 2): ray hits the floor at x = 2.
        let s = Point3::from_ints(0, 0, 4, 1);
        assert_eq!(cast(&s, &Point3::from_ints(1, 0, 2, 1)).unwrap(), (q(2), q(0)));
        assert!(cast(&s, &Point3::from_ints(1, 0, 4, 1)).is_err());
        let (p0, p1) = (Point3::from_ints(0, 0, 1, 1), Point3::from_ints(3, 1, 2, 1));
        let f = focal_point(&p0, &p1).unwrap().unwrap();
        assert_eq!(f, (q(-3), q(-1)));
        let s2 = Point3::from_ints(5, -2, 7, 1);
        let (a, b) = (cast(&s2, &p0).unwrap(), cast(&s2, &p1).unwrap());
        assert!(cross(&a, &b, &f).is_zero());
        let off = (
            &f.0 + BigRational::new(BigInt::from(1), BigInt::from(1000)),
            f.1.clone(),
        );
        assert!(!cross(&a, &b, &off).is_zero());
    }

    #[test]
    fn a_parallel_edge_has_parallel_shadows() {
        let (p0, p1) = (Point3::from_ints(0, 0, 2, 1), Point3::from_ints(3, 1, 2, 1));
        assert_eq!(focal_point(&p0, &p1).unwrap(), None);
        let lights = [Point3::from_ints(1, 1, 5, 1), Point3::from_ints(-4, 2, 9, 1)];
        assert_eq!(edge_shadows(&p0, &p1, &lights).unwrap().through_focal, 2);
        assert!(focal_point(&p0, &p0).is_err());
    }
}
