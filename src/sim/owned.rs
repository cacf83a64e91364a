//! The pair-force loop by owner chunks: the same arithmetic, in the same order, on one thread
//! or many (feature `parallel`), so results are bit-identical for any number of threads.
//!
//! Particles are split into fixed chunks of [`OWNER_CHUNK`] dense indices, and the pair list
//! is grouped by the chunk of each pair's `i`, each group's pairs with `j` in the same chunk
//! first, then its *cross* pairs, whose `j` lies in another chunk
//! ([`NeighborList::rebuild`]). Phase A evaluates every group (one task per group): a
//! same-chunk pair adds its force and torque to `i` and `j`, a cross pair to `i` only and
//! writes the reaction on `j` into its slot. Phase B adds, per chunk (one task each), the
//! reactions of the cross pairs that end in it, in list order. Every particle's force is
//! therefore gravity, then its group's pairs in list order, then the cross reactions in
//! list order: a sequence that depends on neither the thread count nor the build. No pair
//! is evaluated twice; only cross pairs pay for a buffer slot. The first deep overlap
//! reported is the first in list order.
//!
//! [`NeighborList::rebuild`]: crate::neighbor::NeighborList::rebuild

use super::kernel;
use super::Simulation;
use crate::breakage::Breakage;
use crate::contact::ContactLaw;
use crate::dim::Dim;
use crate::integrate::Integrator;
use crate::neighbor::{PairEntry, OWNER_CHUNK};

/// The reaction a cross pair owes its `j` (32 bytes in 2D).
#[derive(Clone, Copy, Debug, Default)]
struct Reaction<D: Dim> {
    force: D::Vector,
    torque_j: D::Angular,
    touching: bool,
}

/// Cross-pair slots and, per chunk, the slots that end in it.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch<D: Dim> {
    slots: Vec<Reaction<D>>,
    /// `slot_start[g]..slot_start[g + 1]`: the slots of group `g`'s cross pairs.
    slot_start: Vec<u32>,
    /// `j` of every slot.
    target: Vec<u32>,
    /// `incoming_start[c]..incoming_start[c + 1]` indexes `incoming` for chunk `c`.
    incoming_start: Vec<u32>,
    /// Slots whose `j` is in each chunk, in slot (= list) order.
    incoming: Vec<u32>,
    /// Rebuild count, particle and pair count the slots were built for.
    built: Option<(u64, usize, usize)>,
}

impl<D: Dim> Scratch<D> {
    fn build<H, S>(
        &mut self,
        pairs: &[PairEntry<H, S>],
        groups: &[u32],
        n: usize,
        key: (u64, usize, usize),
    ) {
        let chunks = n.div_ceil(OWNER_CHUNK);
        self.slot_start.clear();
        self.target.clear();
        self.slot_start.push(0);
        for g in 0..groups.len() / 2 {
            let cross = &pairs[groups[2 * g + 1] as usize..groups[2 * g + 2] as usize];
            self.target.extend(cross.iter().map(|e| e.j));
            self.slot_start.push(self.target.len() as u32);
        }
        self.incoming_start.clear();
        self.incoming_start.resize(chunks + 1, 0);
        for &j in &self.target {
            self.incoming_start[j as usize / OWNER_CHUNK + 1] += 1;
        }
        for c in 0..chunks {
            self.incoming_start[c + 1] += self.incoming_start[c];
        }
        let mut fill: Vec<u32> = self.incoming_start[..chunks].to_vec();
        self.incoming.clear();
        self.incoming.resize(self.target.len(), 0);
        for (slot, &j) in self.target.iter().enumerate() {
            let f = &mut fill[j as usize / OWNER_CHUNK];
            self.incoming[*f as usize] = slot as u32;
            *f += 1;
        }
        self.slots.clear();
        self.slots.resize(self.target.len(), Reaction::default());
        self.built = Some(key);
    }

    /// Heap memory (bytes, by capacity).
    pub(crate) fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.slots.capacity() * size_of::<Reaction<D>>()
            + (self.slot_start.capacity()
                + self.target.capacity()
                + self.incoming_start.capacity()
                + self.incoming.capacity())
                * size_of::<u32>()
    }
}

/// One chunk's force and torque columns in phase B, with the chunk's number.
type ChunkRows<'a, D> = (
    usize,
    (&'a mut [<D as Dim>::Vector], &'a mut [<D as Dim>::Angular]),
);

/// One group's work in phase A.
struct GroupTask<'a, D: Dim, H, S> {
    /// First dense index of the chunk.
    base: usize,
    force: &'a mut [D::Vector],
    torque: &'a mut [D::Angular],
    /// The group's pairs whose `j` is in the chunk too.
    own: &'a mut [PairEntry<H, S>],
    /// The group's cross pairs, aligned with `slots`.
    cross: &'a mut [PairEntry<H, S>],
    slots: &'a mut [Reaction<D>],
}

impl<D: Dim, L: ContactLaw<D>, I: Integrator<D>, B: Breakage<D>> Simulation<D, L, I, B> {
    /// Pair forces onto forces already reset to gravity (see the [module docs](self));
    /// returns the first pair in list order that overlaps by more than the smaller radius.
    pub(super) fn pair_forces_owned(&mut self) -> Option<(usize, usize, f64)> {
        let p = &mut self.particles;
        let n = p.len();
        let key = (self.neighbor.rebuilds(), n, self.neighbor.pairs().len());
        let sc = &mut self.owned;
        if sc.built != Some(key) {
            sc.build(self.neighbor.pairs(), self.neighbor.groups(), n, key);
        }
        let periodic = self.neighbor.periodic().copied();
        let (pairs, groups) = self.neighbor.pairs_and_groups_mut();
        let cols = kernel::columns!(p, n);
        let ctx = kernel::Context {
            law: &self.law,
            breakage: &self.breakage,
            dt: self.dt,
            lever_arm: self.lever_arm,
            periodic: periodic.as_ref(),
        };
        // Split the columns, the pair list and the slots into one task per group.
        let mut tasks = Vec::with_capacity(groups.len() / 2);
        {
            let (mut force, mut torque) = (&mut p.force[..n], &mut p.torque[..n]);
            let (mut pairs, mut slots) = (pairs, &mut sc.slots[..]);
            for g in 0..groups.len() / 2 {
                let len = OWNER_CHUNK.min(force.len());
                let (f, f_rest) = force.split_at_mut(len);
                let (t, t_rest) = torque.split_at_mut(len);
                let (own, p_rest) =
                    pairs.split_at_mut((groups[2 * g + 1] - groups[2 * g]) as usize);
                let (cross, p_rest) =
                    p_rest.split_at_mut((groups[2 * g + 2] - groups[2 * g + 1]) as usize);
                let (sg, s_rest) =
                    slots.split_at_mut((sc.slot_start[g + 1] - sc.slot_start[g]) as usize);
                tasks.push(GroupTask {
                    base: g * OWNER_CHUNK,
                    force: f,
                    torque: t,
                    own,
                    cross,
                    slots: sg,
                });
                (force, torque, pairs, slots) = (f_rest, t_rest, p_rest, s_rest);
            }
        }
        let periodic = ctx.periodic.is_some();
        let phase_a = |task| {
            if periodic {
                evaluate_group::<D, L, B, true>(task, &cols, &ctx)
            } else {
                evaluate_group::<D, L, B, false>(task, &cols, &ctx)
            }
        };
        #[cfg(feature = "parallel")]
        let deep = if rayon::current_num_threads() > 1 && tasks.len() > 1 {
            use rayon::prelude::*;
            let found: Vec<_> = tasks.into_par_iter().map(phase_a).collect();
            found.into_iter().flatten().next()
        } else {
            tasks.into_iter().map(phase_a).fold(None, |a, b| a.or(b))
        };
        #[cfg(not(feature = "parallel"))]
        let deep = tasks.into_iter().map(phase_a).fold(None, |a, b| a.or(b));
        if sc.target.is_empty() {
            return deep;
        }
        // Phase B: the reactions of cross pairs, per chunk in list order.
        let (slots, target) = (&sc.slots[..], &sc.target[..]);
        let (incoming_start, incoming) = (&sc.incoming_start[..], &sc.incoming[..]);
        let phase_b = |(c, (force, torque)): ChunkRows<'_, D>| {
            let base = c * OWNER_CHUNK;
            let range = incoming_start[c] as usize..incoming_start[c + 1] as usize;
            for &slot in &incoming[range] {
                let r = &slots[slot as usize];
                if r.touching {
                    let j = target[slot as usize] as usize - base;
                    force[j] -= r.force;
                    torque[j] += r.torque_j;
                }
            }
        };
        let (force, torque) = (&mut p.force[..n], &mut p.torque[..n]);
        #[cfg(feature = "parallel")]
        if rayon::current_num_threads() > 1 && n > OWNER_CHUNK {
            use rayon::prelude::*;
            force
                .par_chunks_mut(OWNER_CHUNK)
                .zip(torque.par_chunks_mut(OWNER_CHUNK))
                .enumerate()
                .for_each(phase_b);
            return deep;
        }
        force
            .chunks_mut(OWNER_CHUNK)
            .zip(torque.chunks_mut(OWNER_CHUNK))
            .enumerate()
            .for_each(phase_b);
        deep
    }
}

/// Phase A for one group (a function rather than a closure, so that the compiler knows the
/// task's mutable slices alias nothing it reads).
#[inline]
fn evaluate_group<D: Dim, L: ContactLaw<D>, B: Breakage<D>, const PERIODIC: bool>(
    task: GroupTask<'_, D, L::History, B::PairState>,
    cols: &kernel::Columns<'_, D>,
    ctx: &kernel::Context<'_, D, L, B>,
) -> Option<(usize, usize, f64)> {
    let GroupTask {
        base,
        force,
        torque,
        own,
        cross,
        slots,
    } = task;
    // Cut every column to one length, so that one bounds check per index covers them all.
    let n = cols.pos.len();
    let cols = &kernel::Columns {
        pos: &cols.pos[..n],
        vel: &cols.vel[..n],
        spin: &cols.spin[..n],
        radius: &cols.radius[..n],
        inv_mass: &cols.inv_mass[..n],
    };
    // A local copy of the law and the constants: the compiler then knows that the stores
    // into the task's slices do not change them and keeps them in registers.
    let law = ctx.law.clone();
    let ctx = &kernel::Context {
        law: &law,
        breakage: ctx.breakage,
        dt: ctx.dt,
        lever_arm: ctx.lever_arm,
        periodic: ctx.periodic,
    };
    let mut deep = None;
    for e in own.iter_mut() {
        if let Some(out) = kernel::pair::<D, L, B, PERIODIC>(e, cols, ctx) {
            let (i, j) = (e.i as usize - base, e.j as usize - base);
            if out.deep {
                super::note_first(&mut deep, (i + base, j + base, out.overlap));
            }
            force[i] += out.force;
            force[j] -= out.force;
            torque[i] += out.torque_i;
            torque[j] += out.torque_j;
        }
    }
    for (e, slot) in cross.iter_mut().zip(slots.iter_mut()) {
        match kernel::pair::<D, L, B, PERIODIC>(e, cols, ctx) {
            Some(out) => {
                let i = e.i as usize - base;
                if out.deep {
                    super::note_first(&mut deep, (i + base, e.j as usize, out.overlap));
                }
                force[i] += out.force;
                torque[i] += out.torque_i;
                *slot = Reaction {
                    force: out.force,
                    torque_j: out.torque_j,
                    touching: true,
                };
            }
            None => slot.touching = false,
        }
    }
    deep
}
