//! Spatial dimension: 2D disks (scalar spin) and 3D spheres (vector spin) from one code path.
//!
//! Every hot loop in the crate is generic over a [`Dim`], so it is monomorphised for
//! [`D2`] or [`D3`] and compiles to the same code as a hand-written `DVec2`/`DVec3` kernel.
//! Rules for generic code: write `v * k`, not `k * v`; never multiply two vectors (glam's
//! `Mul` is component-wise), use [`VectorOps::dot`].

use glam::{DVec2, DVec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::D2 {}
    impl Sealed for super::D3 {}
}

/// Linear-space operations shared by positions, velocities, forces and (in 3D) spins.
///
/// Implemented for `f64` (2D spin and torque), [`DVec2`] and [`DVec3`].
pub trait VectorOps:
    Copy
    + Default
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + Send
    + Sync
    + 'static
{
    /// The zero element.
    const ZERO: Self;
    /// Number of scalar components.
    const COMPONENTS: usize;
    /// Scalar (dot) product.
    fn dot(self, other: Self) -> f64;
    /// Squared Euclidean norm.
    #[inline]
    fn length_squared(self) -> f64 {
        self.dot(self)
    }
    /// Euclidean norm.
    #[inline]
    fn length(self) -> f64 {
        self.length_squared().sqrt()
    }
    /// `true` when every component is finite.
    fn is_finite(self) -> bool;
    /// Component `k` (0-based, `k < COMPONENTS`).
    fn component(self, k: usize) -> f64;
    /// Builds a value from its components (`c.len() >= COMPONENTS`).
    fn from_components(c: &[f64]) -> Self;
    /// Sum of the components: finite when every component is (NaN and infinities
    /// propagate), so one sum over many values tests them all for finiteness.
    #[inline]
    fn component_sum(self) -> f64 {
        (0..Self::COMPONENTS).map(|k| self.component(k)).sum()
    }
}

impl VectorOps for f64 {
    const ZERO: Self = 0.0;
    const COMPONENTS: usize = 1;
    #[inline]
    fn dot(self, other: Self) -> f64 {
        self * other
    }
    #[inline]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline]
    fn component(self, _k: usize) -> f64 {
        self
    }
    #[inline]
    fn from_components(c: &[f64]) -> Self {
        c[0]
    }
}

impl VectorOps for DVec2 {
    const ZERO: Self = DVec2::ZERO;
    const COMPONENTS: usize = 2;
    #[inline]
    fn dot(self, other: Self) -> f64 {
        DVec2::dot(self, other)
    }
    #[inline]
    fn is_finite(self) -> bool {
        DVec2::is_finite(self)
    }
    #[inline]
    fn component(self, k: usize) -> f64 {
        self[k]
    }
    #[inline]
    fn from_components(c: &[f64]) -> Self {
        DVec2::new(c[0], c[1])
    }
}

impl VectorOps for DVec3 {
    const ZERO: Self = DVec3::ZERO;
    const COMPONENTS: usize = 3;
    #[inline]
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }
    #[inline]
    fn is_finite(self) -> bool {
        DVec3::is_finite(self)
    }
    #[inline]
    fn component(self, k: usize) -> f64 {
        self[k]
    }
    #[inline]
    fn from_components(c: &[f64]) -> Self {
        DVec3::new(c[0], c[1], c[2])
    }
}

/// `serde::Serialize + serde::de::DeserializeOwned` with the `serde` feature, no bound
/// without it. It bounds the vector types of the sealed [`Dim`], so that state types generic
/// over the dimension derive serde's traits.
#[cfg(feature = "serde")]
pub trait MaybeSerde: serde::Serialize + serde::de::DeserializeOwned {}
#[cfg(feature = "serde")]
impl<T: serde::Serialize + serde::de::DeserializeOwned> MaybeSerde for T {}
/// `serde::Serialize + serde::de::DeserializeOwned` with the `serde` feature, no bound
/// without it. It bounds the vector types of the sealed [`Dim`], so that state types generic
/// over the dimension derive serde's traits.
#[cfg(not(feature = "serde"))]
pub trait MaybeSerde {}
#[cfg(not(feature = "serde"))]
impl<T> MaybeSerde for T {}

/// A spatial dimension. Sealed: implemented by [`D2`] and [`D3`] only.
pub trait Dim:
    Copy + Clone + Debug + Default + PartialEq + Send + Sync + 'static + sealed::Sealed
{
    /// Number of spatial dimensions (2 or 3).
    const N: usize;
    /// Position, velocity and force vector (`DVec2` or `DVec3`).
    type Vector: VectorOps + MaybeSerde;
    /// Spin, torque and rotation vector (`f64` about z in 2D, `DVec3` in 3D).
    type Angular: VectorOps + MaybeSerde;
    /// Moment-of-inertia factor `I / (m R^2)`: 1/2 for a disk, 2/5 for a sphere.
    const INERTIA_FACTOR: f64;
    /// Generalised cross product `a x b` (a torque from a lever arm and a force).
    fn cross(a: Self::Vector, b: Self::Vector) -> Self::Angular;
    /// `w x r`: velocity of a point at offset `r` on a body spinning with `w`.
    fn spin_cross(w: Self::Angular, r: Self::Vector) -> Self::Vector;
    /// A rotation with its trigonometry evaluated once (see [`Dim::rotor`]).
    type Rotor: Copy + Debug + Send + Sync;
    /// Rotates `v` by the rotation vector `phi` (2D: angle in rad, counter-clockwise;
    /// 3D: axis times angle). Same as `apply_rotor(rotor(phi), v)`.
    #[inline]
    fn rotate(v: Self::Vector, phi: Self::Angular) -> Self::Vector {
        Self::apply_rotor(Self::rotor(phi), v)
    }
    /// Precomputes the rotation by `phi` (one `sin_cos`), to rotate many vectors by the
    /// same angle (a driven group).
    fn rotor(phi: Self::Angular) -> Self::Rotor;
    /// Applies a precomputed rotation.
    fn apply_rotor(rotor: Self::Rotor, v: Self::Vector) -> Self::Vector;
    /// Particle volume: `pi R^2 L` for a disk of thickness `L`, `4/3 pi R^3` for a sphere
    /// (the thickness is ignored in 3D).
    fn volume(radius: f64, thickness: f64) -> f64;
    /// The fixed direction used as contact normal when two centres coincide exactly
    /// (the unit x vector).
    fn fallback_normal() -> Self::Vector;
    /// Unit vector along axis `k`.
    fn unit(k: usize) -> Self::Vector;
    /// The z component of an angular quantity (spin in rad / time, torque, rotation
    /// angle): the scalar itself in 2D, `w.z` in 3D. The plane of a 2D scene is the 3D
    /// scene's `z = 0` plane, so this is the in-plane rotation in both.
    ///
    /// ```
    /// use grist::{Dim, D2, D3};
    /// use glam::DVec3;
    /// assert_eq!(D2::spin_z(2.5), 2.5);
    /// assert_eq!(D3::spin_z(DVec3::new(1.0, 2.0, 2.5)), 2.5);
    /// ```
    #[inline]
    fn spin_z(w: Self::Angular) -> f64 {
        w.component(Self::Angular::COMPONENTS - 1)
    }
    /// An angular quantity about z of magnitude `w` (rad / time for a spin): `w` in 2D,
    /// `(0, 0, w)` in 3D; the inverse of [`Dim::spin_z`] for a rotation about z.
    ///
    /// ```
    /// use grist::{Dim, D2, D3};
    /// use glam::DVec3;
    /// assert_eq!(D2::angular_z(-3.0), -3.0);
    /// assert_eq!(D3::angular_z(-3.0), DVec3::new(0.0, 0.0, -3.0));
    /// ```
    #[inline]
    fn angular_z(w: f64) -> Self::Angular {
        let mut c = [0.0; 3];
        c[Self::Angular::COMPONENTS - 1] = w;
        Self::Angular::from_components(&c[..Self::Angular::COMPONENTS])
    }
    /// The part of `v` perpendicular to the unit `normal`: `v - (v . n) n`. In 2D it is
    /// computed as `t (v . t)` on the tangent `t = perp(normal)` (the same vector, fewer
    /// operations).
    fn tangential_part(v: Self::Vector, normal: Self::Vector) -> Self::Vector;
    /// The twisting part of a spin (or torque) `w` about the unit contact `normal`:
    /// `(w . n) n` in 3D, zero in 2D (a disk's spin is perpendicular to every in-plane
    /// normal, so 2D contacts have no twist). The rolling part is `w - twist_part(w, n)`.
    fn twist_part(w: Self::Angular, normal: Self::Vector) -> Self::Angular;
    /// Viscous friction capped by Coulomb: `-slip min(m_gamma, cap / |slip|)` (force), for
    /// a slip velocity `slip` perpendicular to the unit contact `normal`, a viscous
    /// coefficient `m_gamma` (mass / time, `m_eff gamma_T` in Eq. 5) and the Coulomb cap
    /// `cap = mu |F_N|` (force). Zero slip gives zero force.
    ///
    /// In 2D the slip lies on the tangent `t = perp(normal)`, so its signed length is the
    /// dot product `u = slip . t` and the capped force is `-t clamp(m_gamma u, -cap, cap)`:
    /// no square root and no division in the force loop. In 3D the slip's length is
    /// needed. A NaN in the viscous force propagates (it is not clamped away).
    fn capped_viscous(
        slip: Self::Vector,
        normal: Self::Vector,
        m_gamma: f64,
        cap: f64,
    ) -> Self::Vector;
}

/// `x` limited to `[-cap, cap]`, NaN kept (the comparisons are false for NaN).
#[inline]
fn clamp_keep_nan(x: f64, cap: f64) -> f64 {
    let x = if x < -cap { -cap } else { x };
    if x > cap {
        cap
    } else {
        x
    }
}

/// Two dimensions: disks with scalar spin about z.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D2;

/// Three dimensions: spheres with vector spin.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D3;

impl Dim for D2 {
    const N: usize = 2;
    type Vector = DVec2;
    type Angular = f64;
    const INERTIA_FACTOR: f64 = 0.5;
    #[inline]
    fn cross(a: DVec2, b: DVec2) -> f64 {
        a.perp_dot(b)
    }
    #[inline]
    fn spin_cross(w: f64, r: DVec2) -> DVec2 {
        r.perp() * w
    }
    /// `(sin phi, cos phi)`.
    type Rotor = (f64, f64);
    #[inline]
    fn rotor(phi: f64) -> (f64, f64) {
        phi.sin_cos()
    }
    #[inline]
    fn apply_rotor((s, c): (f64, f64), v: DVec2) -> DVec2 {
        DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }
    #[inline]
    fn volume(radius: f64, thickness: f64) -> f64 {
        std::f64::consts::PI * radius * radius * thickness
    }
    #[inline]
    fn fallback_normal() -> DVec2 {
        DVec2::X
    }
    #[inline]
    fn unit(k: usize) -> DVec2 {
        if k == 0 {
            DVec2::X
        } else {
            DVec2::Y
        }
    }
    #[inline]
    fn tangential_part(v: DVec2, normal: DVec2) -> DVec2 {
        let t = normal.perp();
        t * v.dot(t)
    }
    #[inline]
    fn twist_part(_w: f64, _normal: DVec2) -> f64 {
        0.0
    }
    #[inline]
    fn capped_viscous(slip: DVec2, normal: DVec2, m_gamma: f64, cap: f64) -> DVec2 {
        let t = normal.perp();
        t * -clamp_keep_nan(m_gamma * slip.dot(t), cap)
    }
}

impl Dim for D3 {
    const N: usize = 3;
    type Vector = DVec3;
    type Angular = DVec3;
    const INERTIA_FACTOR: f64 = 0.4;
    #[inline]
    fn cross(a: DVec3, b: DVec3) -> DVec3 {
        a.cross(b)
    }
    #[inline]
    fn spin_cross(w: DVec3, r: DVec3) -> DVec3 {
        w.cross(r)
    }
    /// Unit axis, `sin`, `cos` of the angle (`None` for the identity).
    type Rotor = Option<(DVec3, f64, f64)>;
    #[inline]
    fn rotor(phi: DVec3) -> Self::Rotor {
        let angle = phi.length();
        if angle == 0.0 {
            return None;
        }
        let (s, c) = angle.sin_cos();
        Some((phi / angle, s, c))
    }
    #[inline]
    fn apply_rotor(rotor: Self::Rotor, v: DVec3) -> DVec3 {
        match rotor {
            None => v,
            // Rodrigues' rotation formula.
            Some((k, s, c)) => v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c)),
        }
    }
    #[inline]
    fn volume(radius: f64, _thickness: f64) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * radius * radius * radius
    }
    #[inline]
    fn fallback_normal() -> DVec3 {
        DVec3::X
    }
    #[inline]
    fn unit(k: usize) -> DVec3 {
        match k {
            0 => DVec3::X,
            1 => DVec3::Y,
            _ => DVec3::Z,
        }
    }
    #[inline]
    fn tangential_part(v: DVec3, normal: DVec3) -> DVec3 {
        v - normal * v.dot(normal)
    }
    #[inline]
    fn twist_part(w: DVec3, normal: DVec3) -> DVec3 {
        normal * w.dot(normal)
    }
    #[inline]
    fn capped_viscous(slip: DVec3, _normal: DVec3, m_gamma: f64, cap: f64) -> DVec3 {
        let s2 = slip.length_squared();
        if s2 == 0.0 {
            return DVec3::ZERO;
        }
        // min(m gamma, cap / s) is the choice `m gamma s > cap` without a branch.
        -(slip * m_gamma.min(cap / s2.sqrt()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both dimensions against the definition `-slip min(m_gamma, cap / |slip|)`: sticking,
    /// sliding in either direction along the tangent, zero slip, and NaN propagation.
    #[test]
    fn capped_viscous_matches_the_definition() {
        let reference = |slip: DVec3, m_gamma: f64, cap: f64| {
            let s = slip.length();
            if s == 0.0 {
                DVec3::ZERO
            } else {
                -slip * m_gamma.min(cap / s)
            }
        };
        let n2 = DVec2::new(0.6, 0.8);
        let t2 = n2.perp();
        for (u, m_gamma, cap) in [
            (0.3, 2.0, 1.0),   // sticking: 0.6 < 1
            (0.3, 2.0, 0.5),   // sliding: 0.6 > 0.5
            (-0.3, 2.0, 0.5),  // sliding backwards
            (-0.3, 2.0, 10.0), // sticking backwards
            (0.0, 2.0, 1.0),   // no slip
            (0.3, 0.0, 1.0),   // frictionless
            (0.3, 2.0, 0.0),   // no normal force
        ] {
            let slip = t2 * u;
            let want = reference(slip.extend(0.0), m_gamma, cap);
            let got = D2::capped_viscous(slip, n2, m_gamma, cap);
            assert!(
                (got - want.truncate()).length() <= 1e-15,
                "2D u {u} m_gamma {m_gamma} cap {cap}: {got} against {want}"
            );
            let n3 = DVec3::new(0.0, 0.6, 0.8);
            let slip3 = DVec3::new(0.0, -0.8, 0.6) * u + DVec3::X * (0.5 * u);
            let want3 = reference(slip3, m_gamma, cap);
            let got3 = D3::capped_viscous(slip3, n3, m_gamma, cap);
            assert!(
                (got3 - want3).length() <= 1e-15,
                "3D u {u}: {got3} against {want3}"
            );
        }
        // Sliding: the force has the cap's length and opposes the slip.
        let f = D2::capped_viscous(t2 * 0.3, n2, 2.0, 0.5);
        assert!((f.length() - 0.5).abs() < 1e-15 && f.dot(t2) < 0.0);
        assert!(D2::capped_viscous(t2 * f64::NAN, n2, 2.0, 0.5).x.is_nan());
        assert!(D2::capped_viscous(t2 * 0.3, n2, f64::NAN, 0.5).x.is_nan());
    }

    #[test]
    fn twist_part_is_the_spin_about_the_normal() {
        assert_eq!(D2::twist_part(3.0, DVec2::new(0.6, 0.8)), 0.0);
        let n = DVec3::new(0.0, 0.6, 0.8);
        let w = DVec3::new(2.0, 1.0, -0.5);
        assert!((D3::twist_part(w, n) - n * 0.2).length() < 1e-15);
        assert!(D3::twist_part(w, n).cross(n).length() < 1e-15);
    }

    #[test]
    fn tangential_part_removes_the_normal_component() {
        let n2 = DVec2::new(0.6, 0.8);
        let v2 = DVec2::new(1.5, -0.25);
        let want2 = v2 - n2 * v2.dot(n2);
        assert!((D2::tangential_part(v2, n2) - want2).length() < 1e-15);
        assert!(D2::tangential_part(n2 * 3.0, n2).length() < 1e-15);
        let n3 = DVec3::new(0.0, 0.6, 0.8);
        let v3 = DVec3::new(0.3, 1.5, -0.25);
        let want3 = v3 - n3 * v3.dot(n3);
        assert!((D3::tangential_part(v3, n3) - want3).length() < 1e-15);
    }

    #[test]
    fn spin_cross_matches_cross_convention_2d() {
        // w x r for w = +z, r = x gives +y.
        assert_eq!(D2::spin_cross(1.0, DVec2::X), DVec2::Y);
        assert_eq!(D2::cross(DVec2::X, DVec2::Y), 1.0);
        let v = D2::rotate(DVec2::X, std::f64::consts::FRAC_PI_2);
        assert!((v - DVec2::Y).length() < 1e-15);
    }

    #[test]
    fn spin_cross_matches_cross_convention_3d() {
        assert_eq!(D3::spin_cross(DVec3::Z, DVec3::X), DVec3::Y);
        let v = D3::rotate(DVec3::X, DVec3::Z * std::f64::consts::FRAC_PI_2);
        assert!((v - DVec3::Y).length() < 1e-15);
    }

    #[test]
    fn volumes_and_inertia() {
        assert!((D2::volume(2.0, 1.0) - 4.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!((D3::volume(1.0, 7.0) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(D2::INERTIA_FACTOR, 0.5);
        assert_eq!(D3::INERTIA_FACTOR, 0.4);
    }
}
