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

/// The rotational kinematics of a contact, for laws that return a rolling or twisting
/// torque ([`crate::contact::ContactLaw::torque`]). The engine builds it only for laws with
/// [`crate::contact::ContactLaw::HAS_TORQUE`], so the force loop of every other law is
/// unchanged.
///
/// Conventions (MODEL.md section 1, derived in `docs/rolling.md`): spins are
/// counter-clockwise positive (2D) or right-handed vectors (3D); `n` points from `j` to `i`.
/// The relative spin is `w_rel = w_i - w_j` (for a wall, `w_j` is the wall's angular
/// velocity, [`crate::boundary::Wall::angular_velocity`]). It splits into
/// - the twisting spin `(w_rel . n) n` ([`Self::twist_spin`]; zero in 2D), and
/// - the rolling spin `w_roll = w_rel - (w_rel . n) n` ([`Self::rolling_spin`]; all of
///   `w_rel` in 2D), whose rolling velocity is `v_r = -R_eff w_roll x n`
///   ([`Self::rolling_velocity`]; in 2D `v_r = -R_eff (w_i - w_j) t` with `t` the +90 degree
///   tangent): the velocity at which the contact point travels over the two surfaces, in
///   the definition of Iwashita & Oda (1998) and Luding (2008). A rigid rotation of the pair
///   (`w_i = w_j`) has `v_r = 0`; two equal gears rolling on each other (`w_i = -w_j`) have
///   `|v_r| = R |w_i|`.
///
/// A law returns its torque `M` on `i`; the engine applies `-M` to `j` (or to the wall), so
/// the pair's angular momentum and its linear momentum are untouched (a couple).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingKinematics<D: Dim> {
    /// Relative spin `w_i - w_j` (rad / time).
    pub relative_spin: D::Angular,
    /// Effective rolling radius `R_eff = R_i R_j / (R_i + R_j)` (length); `R_i` for a wall.
    pub radius_eff: f64,
    /// Equivalent moment of inertia of the relative rotation (mass x length^2),
    /// `I_r = [1 / (I_i + m_i R_i^2) + 1 / (I_j + m_j R_j^2)]^-1` (Ai et al. 2011, model
    /// type C); `I_i + m_i R_i^2` for a wall or a driven partner.
    pub inertia: f64,
}

impl<D: Dim> RollingKinematics<D> {
    /// Kinematics of the pair `i`, `j` from their spins, radii and inverse masses
    /// (`inv_m = 0` for a driven partner).
    #[inline]
    #[must_use]
    pub fn pair(
        (wi, wj): (D::Angular, D::Angular),
        (ri, rj): (f64, f64),
        (inv_mi, inv_mj): (f64, f64),
    ) -> Self {
        // I + m R^2 = (1 + k) m R^2 with k = I / (m R^2).
        let k1 = 1.0 + D::INERTIA_FACTOR;
        Self {
            relative_spin: wi - wj,
            radius_eff: ri * rj / (ri + rj),
            inertia: k1 / (inv_mi / (ri * ri) + inv_mj / (rj * rj)),
        }
    }

    /// Kinematics of particle `i` (spin `wi`, radius `ri`, mass `mi`) against a wall
    /// spinning with `wall_spin`.
    #[inline]
    #[must_use]
    pub fn wall(wi: D::Angular, ri: f64, mi: f64, wall_spin: D::Angular) -> Self {
        Self {
            relative_spin: wi - wall_spin,
            radius_eff: ri,
            inertia: (1.0 + D::INERTIA_FACTOR) * mi * ri * ri,
        }
    }

    /// The rolling spin `w_rel - (w_rel . n) n` about the unit contact `normal`
    /// (rad / time; `w_i - w_j` in 2D).
    #[inline]
    #[must_use]
    pub fn rolling_spin(&self, normal: D::Vector) -> D::Angular {
        self.relative_spin - D::twist_part(self.relative_spin, normal)
    }

    /// The twisting spin `(w_rel . n) n` (rad / time; zero in 2D).
    #[inline]
    #[must_use]
    pub fn twist_spin(&self, normal: D::Vector) -> D::Angular {
        D::twist_part(self.relative_spin, normal)
    }

    /// The rolling velocity `v_r = -R_eff w_roll x n` (length / time), perpendicular to
    /// `n`.
    #[inline]
    #[must_use]
    pub fn rolling_velocity(&self, normal: D::Vector) -> D::Vector {
        -D::spin_cross(self.rolling_spin(normal), normal) * self.radius_eff
    }

    /// The same contact seen from `j`: relative spin reversed.
    #[must_use]
    pub fn swapped(&self) -> Self {
        Self {
            relative_spin: -self.relative_spin,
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
    fn rolling_kinematics_of_gears_and_rigid_rotation() {
        // Equal disks, centres fixed, i above j: counter-rotating like gears they roll
        // without slip, and the rolling velocity is R_eff (w_i - w_j) = R w in size.
        let n = DVec2::Y;
        let g = RollingKinematics::<D2>::pair((3.0, -3.0), (1.0, 1.0), (1.0, 1.0));
        assert_eq!(g.radius_eff, 0.5);
        assert!((g.rolling_velocity(n) - DVec2::new(3.0, 0.0)).length() < 1e-15);
        // The same spin on both: no rolling. I_r = 1.5 m R^2 / 2 for equal disks.
        let r = RollingKinematics::<D2>::pair((3.0, 3.0), (1.0, 1.0), (0.5, 0.5));
        assert_eq!(r.rolling_spin(n), 0.0);
        assert!((r.inertia - 1.5).abs() < 1e-15);
        // A wall: R_eff = R_i, I_r = (1 + 1/2) m R^2; a driven partner (inv_m = 0) likewise.
        let w = RollingKinematics::<D2>::wall(2.0, 0.5, 4.0, 0.5);
        assert_eq!((w.relative_spin, w.radius_eff, w.inertia), (1.5, 0.5, 1.5));
        let d = RollingKinematics::<D2>::pair((2.0, 0.5), (0.5, 0.7), (0.25, 0.0));
        assert!((d.inertia - 1.5).abs() < 1e-15);
        // 3D: the twist about n is split off.
        let k = RollingKinematics::<crate::dim::D3>::pair(
            (glam::DVec3::new(1.0, 2.0, 3.0), glam::DVec3::ZERO),
            (1.0, 1.0),
            (1.0, 1.0),
        );
        let n3 = glam::DVec3::Z;
        assert_eq!(k.twist_spin(n3), glam::DVec3::new(0.0, 0.0, 3.0));
        assert_eq!(k.rolling_spin(n3), glam::DVec3::new(1.0, 2.0, 0.0));
        assert!(k.rolling_velocity(n3).dot(n3).abs() < 1e-15);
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
