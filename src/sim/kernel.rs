//! The per-pair force kernel shared by the serial and the parallel force loops.

use crate::breakage::Breakage;
use crate::contact::{touching_geometry, ContactLaw, LeverArm, RollingKinematics};
use crate::dim::{Dim, VectorOps};
use crate::neighbor::PairEntry;
use crate::periodic::PeriodicBox;

/// The particle columns the kernel reads.
pub(super) struct Columns<'a, D: Dim> {
    pub pos: &'a [D::Vector],
    pub vel: &'a [D::Vector],
    pub spin: &'a [D::Angular],
    pub radius: &'a [f64],
    pub inv_mass: &'a [f64],
}

/// Borrows the kernel's columns of `$p` (a `&mut Particles`) field by field, so that
/// `force` and `torque` stay free for mutable borrows.
macro_rules! columns {
    ($p:expr, $n:expr) => {
        $crate::sim::kernel::Columns {
            pos: &$p.pos[..$n],
            vel: &$p.vel[..$n],
            spin: &$p.spin[..$n],
            radius: &$p.radius[..$n],
            inv_mass: &$p.inv_mass[..$n],
        }
    };
}
pub(super) use columns;

/// Everything but the particles that a pair evaluation needs.
pub(super) struct Context<'a, D: Dim, L, B> {
    pub law: &'a L,
    pub breakage: &'a B,
    pub dt: f64,
    pub lever_arm: LeverArm,
    /// The periodic box: separations are its minimum images.
    pub periodic: Option<&'a PeriodicBox<D>>,
}

/// Result of one touching pair: force on `i` (the opposite acts on `j`) and both torques
/// (the lever-arm torques of `F_T` plus the law's couple, if it has one).
#[derive(Clone, Copy, Debug)]
pub(super) struct PairForce<D: Dim> {
    pub force: D::Vector,
    pub torque_i: D::Angular,
    pub torque_j: D::Angular,
    pub overlap: f64,
    /// Overlap beyond the smaller radius that the breakage model does not allow.
    pub deep: bool,
}

/// Evaluates the pair `e`: `None` (and the pair's state reset) when it does not touch.
/// `PERIODIC` (the loops pick it once per pass) takes the minimum image of the separation
/// in `ctx.periodic`; without it the non-periodic loop has no trace of the box.
#[inline(always)]
pub(super) fn pair<D: Dim, L: ContactLaw<D>, B: Breakage<D>, const PERIODIC: bool>(
    e: &mut PairEntry<L::History, B::PairState>,
    c: &Columns<'_, D>,
    ctx: &Context<'_, D, L, B>,
) -> Option<PairForce<D>> {
    let (i, j) = (e.i as usize, e.j as usize);
    // Overlap test first: only touching pairs load velocities and masses.
    let mut d = c.pos[i] - c.pos[j];
    if PERIODIC {
        if let Some(b) = ctx.periodic {
            d = b.min_image(d);
        }
    }
    let dist2 = d.length_squared();
    let (ri, rj) = (c.radius[i], c.radius[j]);
    let rsum = ri + rj;
    if dist2 >= rsum * rsum {
        if e.touching {
            e.touching = false;
            e.history = L::History::default();
            e.state = B::PairState::default();
            e.normal_force = 0.0;
        }
        return None;
    }
    let g = touching_geometry::<D>(
        d,
        dist2,
        (c.vel[i], c.vel[j]),
        (c.spin[i], c.spin[j]),
        (ri, rj),
        (c.inv_mass[i], c.inv_mass[j]),
        ctx.dt,
    );
    let mut f = ctx.law.force(&g, &mut e.history);
    ctx.breakage.modify_force(&mut e.state, &g, &mut f);
    e.touching = true;
    e.normal_force = f.normal;
    // Radii are positive and finite (validated), so a plain comparison picks the smaller.
    let smaller = if ri < rj { ri } else { rj };
    let deep = g.overlap > smaller && !ctx.breakage.allows_deep_overlap(&e.state);
    let nxt = D::cross(g.normal, f.tangential);
    let mut torque_i = -(nxt * ctx.lever_arm.length(g.radius_i, g.overlap));
    let mut torque_j = -(nxt * ctx.lever_arm.length(g.radius_j, g.overlap));
    // A compile-time constant: laws without torques keep the loop above unchanged.
    if L::HAS_TORQUE {
        let k = RollingKinematics::pair(
            (c.spin[i], c.spin[j]),
            (ri, rj),
            (c.inv_mass[i], c.inv_mass[j]),
        );
        let m = ctx.law.torque(&g, &k, &mut e.history, &f);
        // A couple: M on i, -M on j.
        torque_i += m;
        torque_j -= m;
    }
    Some(PairForce {
        force: g.normal * f.normal + f.tangential,
        torque_i,
        torque_j,
        overlap: g.overlap,
        deep,
    })
}
