//! Narrow phase: the geometry of one contact.

use crate::dim::{Dim, VectorOps};

/// Which lever arm carries the tangential force into torques (MODEL.md section 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LeverArm {
    /// The particle radius `R_i` (the paper's choice). Angular momentum is then not exactly
    /// conserved in a collision (about 4e-4 of it lost per impact at 10 cm/s).
    #[default]
    Radius,
    /// The distance from the centre to the contact point, `R_i - xi / 2`. Angular momentum
    /// is conserved to rounding.
    ContactPoint,
}

impl LeverArm {
    /// Length of the lever arm of a particle of `radius` in a contact with `overlap`
    /// (length): `R_i` or `R_i - xi / 2`, computed as `R_i - k xi` with `k` 0 or 1/2 so
    /// that the force loop has no branch on the choice.
    #[inline]
    #[must_use]
    pub fn length(self, radius: f64, overlap: f64) -> f64 {
        let k = match self {
            Self::Radius => 0.0,
            Self::ContactPoint => 0.5,
        };
        radius - k * overlap
    }
}

/// Geometry of a contact between particle `i` and partner `j` (a particle or a wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactGeometry<D: Dim> {
    /// Unit normal from `j` to `i`.
    pub normal: D::Vector,
    /// Overlap `xi = R_i + R_j - |r_ij|` (length); positive when touching.
    pub overlap: f64,
    /// Normal relative velocity `(v_i - v_j) . n` (negative while approaching; `= -xi_dot`).
    pub normal_velocity: f64,
    /// Tangential slip velocity of `i` relative to `j` at the contact point (perpendicular
    /// to `n`): `v_s - (v_s . n) n` with `v_s = v_ij - (R_i w_i + R_j w_j) x n`.
    pub slip: D::Vector,
    /// Effective mass `m_i m_j / (m_i + m_j)` (Eq. 7); `m_i` for a driven or wall partner.
    pub m_eff: f64,
    /// Radius of `i` (length).
    pub radius_i: f64,
    /// Radius of `j` (length); `f64::INFINITY` for an analytic wall.
    pub radius_j: f64,
    /// Time step of the current step (time), for laws that integrate history.
    pub dt: f64,
}

impl<D: Dim> ContactGeometry<D> {
    /// Returns the geometry with `i` and `j` exchanged (normal reversed, slip reversed).
    /// `v_t`, `F_N` and `|F_T|` of a correct law are invariant under this swap.
    #[must_use]
    pub fn swapped(&self) -> Self {
        Self {
            normal: -self.normal,
            slip: -self.slip,
            radius_i: self.radius_j,
            radius_j: self.radius_i,
            ..*self
        }
    }
}

/// Geometry of the pair `i`, `j`, or `None` when they do not overlap.
///
/// Coincident centres (`|r_ij| = 0`) use [`Dim::fallback_normal`] (+x), so no NaN arises.
#[allow(clippy::too_many_arguments)]
#[inline]
#[must_use]
pub fn pair_geometry<D: Dim>(
    (xi, xj): (D::Vector, D::Vector),
    (vi, vj): (D::Vector, D::Vector),
    (wi, wj): (D::Angular, D::Angular),
    (ri, rj): (f64, f64),
    (inv_mi, inv_mj): (f64, f64),
    dt: f64,
) -> Option<ContactGeometry<D>> {
    let d = xi - xj;
    let dist2 = d.length_squared();
    let rsum = ri + rj;
    if dist2 >= rsum * rsum {
        return None;
    }
    Some(touching_geometry(
        d,
        dist2,
        (vi, vj),
        (wi, wj),
        (ri, rj),
        (inv_mi, inv_mj),
        dt,
    ))
}

/// [`pair_geometry`] of a pair known to overlap, from its separation `d = x_i - x_j` and
/// `dist2 = |d|^2 < (R_i + R_j)^2` (the force loop tests the overlap before it loads the
/// velocities).
#[allow(clippy::too_many_arguments)]
#[inline]
#[must_use]
pub(crate) fn touching_geometry<D: Dim>(
    d: D::Vector,
    dist2: f64,
    (vi, vj): (D::Vector, D::Vector),
    (wi, wj): (D::Angular, D::Angular),
    (ri, rj): (f64, f64),
    (inv_mi, inv_mj): (f64, f64),
    dt: f64,
) -> ContactGeometry<D> {
    let rsum = ri + rj;
    let dist = dist2.sqrt();
    let inv_sum = inv_mi + inv_mj;
    // One division gives both 1 / |d| and m_eff = 1 / (1/m_i + 1/m_j):
    // q = 1 / (|d| inv_sum), so 1 / |d| = q inv_sum and m_eff = q |d|.
    let (normal, m_eff) = if dist > 0.0 {
        let q = 1.0 / (dist * inv_sum);
        (d * (q * inv_sum), q * dist)
    } else {
        (D::fallback_normal(), 1.0 / inv_sum)
    };
    let vij = vi - vj;
    let vs = vij - D::spin_cross(wi * ri + wj * rj, normal);
    let vn = vij.dot(normal);
    let slip = D::tangential_part(vs, normal);
    ContactGeometry {
        normal,
        overlap: rsum - dist,
        normal_velocity: vn,
        slip,
        m_eff,
        radius_i: ri,
        radius_j: rj,
        dt,
    }
}

/// Geometry of particle `i` against a wall surface: `normal` is the wall's unit normal at
/// the contact (pointing from the wall into the particle), `overlap` the penetration and
/// `wall_velocity` the velocity of the wall's surface at the contact point.
#[inline]
#[must_use]
pub fn wall_geometry<D: Dim>(
    normal: D::Vector,
    overlap: f64,
    (vi, wi): (D::Vector, D::Angular),
    wall_velocity: D::Vector,
    ri: f64,
    mass_i: f64,
    dt: f64,
) -> ContactGeometry<D> {
    let vij = vi - wall_velocity;
    let vs = vij - D::spin_cross(wi * ri, normal);
    let vn = vij.dot(normal);
    ContactGeometry {
        normal,
        overlap,
        normal_velocity: vn,
        slip: D::tangential_part(vs, normal),
        m_eff: mass_i,
        radius_i: ri,
        radius_j: f64::INFINITY,
        dt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    #[test]
    fn rolling_disk_has_zero_slip() {
        // Disk i of radius 1 above disk j (fixed), i rolls to +x: spin must be negative
        // (clockwise) for rolling without slip on a surface below it... on a flat wall.
        let n = DVec2::Y;
        let v = DVec2::new(2.0, 0.0);
        let g = wall_geometry::<D2>(n, 0.01, (v, -2.0), DVec2::ZERO, 1.0, 1.0, 1e-3);
        assert!(g.slip.length() < 1e-15, "slip = {:?}", g.slip);
    }

    #[test]
    fn coincident_centres_use_fallback_normal() {
        let g = pair_geometry::<D2>(
            (DVec2::ZERO, DVec2::ZERO),
            (DVec2::ZERO, DVec2::ZERO),
            (0.0, 0.0),
            (1.0, 1.0),
            (1.0, 1.0),
            1e-3,
        )
        .unwrap();
        assert_eq!(g.normal, DVec2::X);
        assert_eq!(g.overlap, 2.0);
        assert_eq!(g.m_eff, 0.5);
    }

    #[test]
    fn slip_is_swap_invariant() {
        let a = pair_geometry::<D2>(
            (DVec2::new(0.0, 0.0), DVec2::new(1.5, 0.3)),
            (DVec2::new(1.0, 0.2), DVec2::new(-0.4, 0.7)),
            (3.0, -1.0),
            (1.0, 0.7),
            (1.0, 2.0),
            1e-3,
        )
        .unwrap();
        let b = pair_geometry::<D2>(
            (DVec2::new(1.5, 0.3), DVec2::new(0.0, 0.0)),
            (DVec2::new(-0.4, 0.7), DVec2::new(1.0, 0.2)),
            (-1.0, 3.0),
            (0.7, 1.0),
            (2.0, 1.0),
            1e-3,
        )
        .unwrap();
        assert!((a.slip + b.slip).length() < 1e-14);
        assert!((a.normal + b.normal).length() < 1e-14);
        assert!((a.normal_velocity - b.normal_velocity).abs() < 1e-14);
    }
}
