//! Broad phase: a uniform cell grid feeding a Verlet pair list with a skin.
//!
//! The list holds every pair whose gap is below the skin, `|r_ij| < R_i + R_j + skin`, and is
//! rebuilt only when some particle moved more than half the skin since the last rebuild
//! (then no pair can have come into contact unseen). Cells are `2 R_max + skin` wide, so the
//! grid is correct for any size distribution (fragments 20x smaller than grains included);
//! each cell is checked against itself and its half-shell of neighbours.
//!
//! Pairs are stored with the lower [`ParticleId`] as `i`, so a pair keeps
//! its orientation across rebuilds, and per-pair state (law history, breakage state) of
//! touching pairs is carried over by id. Pairs of two driven particles are never listed.
//! The list is grouped by the owner chunk of `i` (4096 dense indices per chunk), and within
//! blocks of 1024 pairs of a group the pairs touching at the rebuild come first.
//!
//! With a [`PeriodicBox`] the grid spans the box along its periodic axes and the stencil
//! wraps there; pair distances and the half-skin displacements are minimum images
//! (`crate::periodic`).

use crate::dim::{Dim, VectorOps};
use crate::particles::{ParticleId, Particles};
use crate::periodic::PeriodicBox;

/// Pairs per block of the touching-first order of [`NeighborList::rebuild`].
const PARTITION_BLOCK: usize = 1024;

/// Particles per owner chunk: the force loop's unit of work. The pair list is grouped by the
/// chunk of each pair's `i` (dense index / `OWNER_CHUNK`); fixed, so that the order of the
/// list, and with it every force sum, does not depend on the number of threads.
pub(crate) const OWNER_CHUNK: usize = 4096;

/// One listed pair with its per-contact state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PairEntry<H, S> {
    /// Dense index of the particle with the lower id.
    pub i: u32,
    /// Dense index of the particle with the higher id.
    pub j: u32,
    /// Contact-law history.
    pub history: H,
    /// Breakage (or other model) per-pair state.
    pub state: S,
    /// Normal force of the last evaluation (0 when not touching).
    pub normal_force: f64,
    /// Whether the pair touched at the last evaluation.
    pub touching: bool,
}

/// The Verlet pair list and its cell-grid scratch space.
#[derive(Clone, Debug)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "H: serde::Serialize, S: serde::Serialize",
        deserialize = "H: serde::Deserialize<'de>, S: serde::Deserialize<'de>"
    ))
)]
pub struct NeighborList<D: Dim, H, S> {
    skin: f64,
    pairs: Vec<PairEntry<H, S>>,
    reference: Vec<D::Vector>,
    dirty: bool,
    rebuilds: u64,
    // scratch (not part of a checkpoint: every rebuild refills it)
    #[cfg_attr(feature = "serde", serde(skip))]
    cell_of: Vec<u32>,
    #[cfg_attr(feature = "serde", serde(skip))]
    cell_start: Vec<u32>,
    #[cfg_attr(feature = "serde", serde(skip))]
    cell_items: Vec<u32>,
    #[cfg_attr(feature = "serde", serde(skip))]
    carry: Vec<(u64, H, S)>,
    /// Particle ids at the last rebuild: the dense indices stored in `pairs` refer to them.
    stale_ids: Vec<ParticleId>,
    pending: Vec<(u64, H, S)>,
    #[cfg_attr(feature = "serde", serde(skip))]
    spare: Vec<PairEntry<H, S>>,
    /// Bucket offsets: group `g`'s same-chunk pairs, then its cross pairs (see `groups`).
    group_start: Vec<u32>,
    #[cfg_attr(feature = "serde", serde(skip))]
    grid: Grid,
    /// Smallest radius at the last rebuild (infinite before the first, or when empty).
    min_radius: f64,
    /// The periodic box, if any (pair distances and displacements are minimum images).
    periodic: Option<PeriodicBox<D>>,
}

#[inline]
fn pair_key(a: u32, b: u32) -> u64 {
    (u64::from(a) << 32) | u64::from(b)
}

impl<D: Dim, H: Copy + Default + PartialEq, S: Copy + Default + PartialEq> NeighborList<D, H, S> {
    /// An empty list with the given skin (length), to be built on first use.
    #[must_use]
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            pairs: Vec::new(),
            reference: Vec::new(),
            dirty: true,
            rebuilds: 0,
            cell_of: Vec::new(),
            cell_start: Vec::new(),
            cell_items: Vec::new(),
            carry: Vec::new(),
            stale_ids: Vec::new(),
            pending: Vec::new(),
            spare: Vec::new(),
            group_start: Vec::new(),
            grid: Grid::default(),
            min_radius: f64::INFINITY,
            periodic: None,
        }
    }
    /// The list for a periodic box (`None`: no periodic axis); invalidates the list.
    #[must_use]
    pub fn with_periodic(mut self, periodic: Option<PeriodicBox<D>>) -> Self {
        self.periodic = periodic;
        self.dirty = true;
        self
    }
    /// The periodic box, if any.
    #[must_use]
    pub fn periodic(&self) -> Option<&PeriodicBox<D>> {
        self.periodic.as_ref()
    }
    /// The skin (length).
    #[must_use]
    pub fn skin(&self) -> f64 {
        self.skin
    }
    /// The listed pairs.
    #[must_use]
    pub fn pairs(&self) -> &[PairEntry<H, S>] {
        &self.pairs
    }
    /// Mutable access to the listed pairs (state only: do not change `i`, `j`).
    pub fn pairs_mut(&mut self) -> &mut [PairEntry<H, S>] {
        &mut self.pairs
    }
    /// Offsets of the owner-chunk groups of the pair list (see `OWNER_CHUNK`): group `g`'s
    /// pairs with `j` in the same chunk are `pairs()[groups()[2 g]..groups()[2 g + 1]]`, its
    /// cross pairs `pairs()[groups()[2 g + 1]..groups()[2 g + 2]]`.
    #[must_use]
    #[cfg_attr(not(feature = "parallel"), allow(dead_code))]
    pub(crate) fn groups(&self) -> &[u32] {
        &self.group_start
    }
    /// The pairs and the group offsets (mutable pairs: state only).
    #[cfg_attr(not(feature = "parallel"), allow(dead_code))]
    pub(crate) fn pairs_and_groups_mut(&mut self) -> (&mut [PairEntry<H, S>], &[u32]) {
        (&mut self.pairs, &self.group_start)
    }
    /// Smallest particle radius at the last rebuild (length; infinite before the first
    /// rebuild or for an empty store). Insertions and removals invalidate the list, so it
    /// is current whenever the list is.
    #[must_use]
    pub fn min_radius(&self) -> f64 {
        self.min_radius
    }
    /// Number of rebuilds so far.
    #[must_use]
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }
    /// Heap memory held by the list and its scratch space (bytes, by capacity).
    #[must_use]
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        (self.pairs.capacity() + self.spare.capacity()) * size_of::<PairEntry<H, S>>()
            + self.reference.capacity() * size_of::<D::Vector>()
            + (self.cell_of.capacity() + self.cell_start.capacity() + self.cell_items.capacity())
                * size_of::<u32>()
            + (self.carry.capacity() + self.pending.capacity()) * size_of::<(u64, H, S)>()
            + self.stale_ids.capacity() * size_of::<ParticleId>()
            + self.group_start.capacity() * size_of::<u32>()
    }
    /// Checks that the stored pairs can be used with `n` particles (for a list read from a
    /// checkpoint); names the first inconsistency.
    #[cfg(feature = "serde")]
    pub(crate) fn check_consistent(&self, n: usize) -> Result<(), &'static str> {
        if !(self.skin.is_finite() && self.skin >= 0.0) {
            return Err("pair list skin");
        }
        if let Some(b) = &self.periodic {
            let axes = [0, 1, 2].map(|k| b.is_periodic(k));
            if PeriodicBox::<D>::new(axes, b.lo(), b.hi()).as_ref() != Ok(b) {
                return Err("periodic box");
            }
        }
        // A list that is current is used as it is (indices into the particle columns and
        // the owner-chunk groups); a stale one only through `stale_ids`, before a rebuild.
        let current = !self.dirty && self.reference.len() == n;
        let bound = if current { n } else { self.stale_ids.len() };
        if current && self.stale_ids.len() != n {
            return Err("pair list ids of the last rebuild");
        }
        if self
            .pairs
            .iter()
            .any(|e| e.i as usize >= bound || e.j as usize >= bound)
        {
            return Err("pair list index out of range");
        }
        if current && n > 0 {
            let g = &self.group_start;
            if g.len() != 2 * n.div_ceil(OWNER_CHUNK) + 1
                || g[0] != 0
                || g.windows(2).any(|w| w[0] > w[1])
                || g[g.len() - 1] as usize != self.pairs.len()
            {
                return Err("pair list owner-chunk groups");
            }
            for (k, w) in g.windows(2).enumerate() {
                let (chunk, cross) = (k / 2, k % 2 == 1);
                if self.pairs[w[0] as usize..w[1] as usize].iter().any(|e| {
                    e.i as usize / OWNER_CHUNK != chunk
                        || (e.j as usize / OWNER_CHUNK != chunk) != cross
                }) {
                    return Err("pair list owner-chunk groups");
                }
            }
        }
        Ok(())
    }

    /// Forces a rebuild at the next [`Self::update`] (after insertions and removals).
    pub fn invalidate(&mut self) {
        self.dirty = true;
    }

    /// `true` when the list must be rebuilt before forces are evaluated.
    #[must_use]
    pub fn needs_rebuild(&self, p: &Particles<D>) -> bool {
        if self.dirty || self.reference.len() != p.len() {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        if let Some(b) = &self.periodic {
            return p
                .pos
                .iter()
                .zip(&self.reference)
                .any(|(x, r)| b.min_image(*x - *r).length_squared() > limit);
        }
        p.pos
            .iter()
            .zip(&self.reference)
            .any(|(x, r)| (*x - *r).length_squared() > limit)
    }

    /// The reference positions of the last rebuild and the squared half skin, when the
    /// list is current for `n` particles (not invalidated, same count); `None` when it must
    /// be rebuilt whatever the positions. With these a caller can fold the displacement
    /// test of [`Self::needs_rebuild`] into a pass of its own over the positions.
    #[must_use]
    pub fn displacement_reference(&self, n: usize) -> Option<(&[D::Vector], f64)> {
        if self.dirty || self.reference.len() != n {
            None
        } else {
            Some((&self.reference, 0.25 * self.skin * self.skin))
        }
    }

    /// Rebuilds if needed; returns whether it did.
    pub fn update(&mut self, p: &Particles<D>) -> bool {
        if self.needs_rebuild(p) {
            self.rebuild(p);
            true
        } else {
            false
        }
    }

    /// Rebuilds the list from scratch, carrying the state of touching pairs over by id.
    pub fn rebuild(&mut self, p: &Particles<D>) {
        self.rebuilds += 1;
        self.dirty = false;
        self.reference.clone_from(&p.pos);
        // Remember the state of pairs in contact, keyed by ids (the dense indices in the old
        // list may be stale after removals, so translate through the stored ids).
        self.carry.clear();
        // Without per-pair state (zero-sized history and model state, as for the paper's
        // law without breakage) there is nothing to carry: `touching` is set from the
        // geometry below.
        let stateless = std::mem::size_of::<H>() == 0 && std::mem::size_of::<S>() == 0;
        for e in self.pairs.iter().filter(|_| !stateless) {
            if e.touching || e.history != H::default() || e.state != S::default() {
                if let (Some(a), Some(b)) = (self.stale_id(e.i), self.stale_id(e.j)) {
                    self.carry.push((pair_key(a, b), e.history, e.state));
                }
            }
        }
        self.carry.append(&mut self.pending);
        self.carry.sort_by_key(|c| c.0);
        // Keep the last entry of equal keys (seeded states override carried ones).
        self.carry.reverse();
        self.carry.dedup_by_key(|c| c.0);
        self.carry.reverse();
        self.pairs.clear();
        let n = p.len();
        if n == 0 {
            self.min_radius = f64::INFINITY;
            self.stale_ids.clear();
            self.group_start.clear();
            self.group_start.push(0);
            return;
        }
        self.build_grid(p);
        // The minimum image only where there is a box (a constant of each loop).
        if self.periodic.is_some() {
            self.find_pairs::<true>(p);
        } else {
            self.find_pairs::<false>(p);
        }
        if !self.carry.is_empty() {
            for e in &mut self.pairs {
                let key = pair_key(p.id[e.i as usize].0, p.id[e.j as usize].0);
                if let Ok(k) = self.carry.binary_search_by_key(&key, |c| c.0) {
                    e.history = self.carry[k].1;
                    e.state = self.carry[k].2;
                    e.touching = true;
                }
            }
        }
        // Group the pairs by the owner chunk of `i` (stable: cell order within a group), the
        // unit of work of the force loop (`crate::sim`), each group's pairs whose `j` is in
        // the same chunk first, then its cross pairs. Then, in every block of
        // PARTITION_BLOCK pairs of each part, touching pairs first, then the others, each in
        // cell order: the force loop's overlap test then follows long runs of equal
        // outcomes, which a branch predictor learns, instead of a random mix of about two
        // touching pairs in three (measured: up to 19 % more particle-steps per second,
        // docs/performance.md). Blocks keep the two runs over nearby particles.
        let buckets = 2 * n.div_ceil(OWNER_CHUNK);
        let bucket = |e: &PairEntry<H, S>| {
            let g = e.i as usize / OWNER_CHUNK;
            2 * g + usize::from(e.j as usize / OWNER_CHUNK != g)
        };
        self.group_start.clear();
        self.group_start.resize(buckets + 1, 0);
        for e in &self.pairs {
            self.group_start[bucket(e) + 1] += 1;
        }
        for k in 0..buckets {
            self.group_start[k + 1] += self.group_start[k];
        }
        // Scatter into a fresh list and drop the unsorted one: no second list-sized buffer
        // stays allocated between rebuilds.
        let unsorted = std::mem::take(&mut self.pairs);
        self.pairs.resize(
            unsorted.len(),
            PairEntry {
                i: 0,
                j: 0,
                history: H::default(),
                state: S::default(),
                normal_force: 0.0,
                touching: false,
            },
        );
        let mut fill: Vec<u32> = self.group_start[..buckets].to_vec();
        for e in &unsorted {
            let slot = &mut fill[bucket(e)];
            self.pairs[*slot as usize] = *e;
            *slot += 1;
        }
        drop(unsorted);
        for k in 0..buckets {
            let part =
                &mut self.pairs[self.group_start[k] as usize..self.group_start[k + 1] as usize];
            for chunk in part.chunks_mut(PARTITION_BLOCK) {
                self.spare.clear();
                self.spare
                    .extend(chunk.iter().filter(|e| e.touching).copied());
                self.spare
                    .extend(chunk.iter().filter(|e| !e.touching).copied());
                chunk.copy_from_slice(&self.spare);
            }
        }
        self.stale_ids.clone_from(&p.id);
    }
}

impl<D: Dim, H: Copy + Default + PartialEq, S: Copy + Default + PartialEq> NeighborList<D, H, S> {
    #[inline]
    fn stale_id(&self, i: u32) -> Option<u32> {
        self.stale_ids.get(i as usize).map(|id| id.0)
    }

    /// Ids of the pair at `entry` as they were at the last rebuild.
    #[must_use]
    pub fn ids_of(&self, entry: &PairEntry<H, S>) -> Option<(ParticleId, ParticleId)> {
        Some((
            *self.stale_ids.get(entry.i as usize)?,
            *self.stale_ids.get(entry.j as usize)?,
        ))
    }

    /// Sets the state of the pair `(a, b)` so that it is carried into the next rebuild
    /// (used for pairs created by an edit, such as twin fragments). The list is invalidated.
    pub fn seed_state(&mut self, a: ParticleId, b: ParticleId, history: H, state: S) {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        self.pending.push((pair_key(lo.0, hi.0), history, state));
        self.dirty = true;
    }

    fn build_grid(&mut self, p: &Particles<D>) {
        let n = p.len();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut rmax: f64 = 0.0;
        let mut rmin = f64::INFINITY;
        for (x, r) in p.pos.iter().zip(&p.radius) {
            for k in 0..D::N {
                let c = x.component(k);
                lo[k] = lo[k].min(c);
                hi[k] = hi[k].max(c);
            }
            rmax = rmax.max(*r);
            rmin = rmin.min(*r);
        }
        self.min_radius = rmin;
        // Along a periodic axis the grid spans the box (positions are wrapped into it).
        let periodic = self.periodic;
        let period = |k: usize| periodic.map_or(f64::INFINITY, |b| b.period(k));
        for k in 0..D::N {
            if let Some(b) = periodic.filter(|b| b.is_periodic(k)) {
                lo[k] = b.lo().component(k);
                hi[k] = b.hi().component(k);
            }
        }
        let mut cell = 2.0 * rmax + self.skin;
        // Keep the number of cells O(N) even for sparse scenes.
        let max_cells = (4 * n).max(64) as f64;
        // Cells per axis; `None` when the extent or the cell size is not finite (positions
        // at +-1e308, radii near f64::MAX): one cell then holds everything, which is slow
        // (all pairs) but correct and terminates. The builder refuses such a domain by name.
        let dims_for = |cell: f64| -> Option<[f64; 3]> {
            let mut d = [1.0; 3];
            for k in 0..D::N {
                if period(k).is_finite() {
                    // Whole cells of at least `cell` across the period; fewer than three
                    // would make the wrapped stencil visit a neighbour twice: one cell.
                    let c = (period(k) / cell).floor();
                    d[k] = if c >= 3.0 { c } else { 1.0 };
                    continue;
                }
                let c = ((hi[k] - lo[k]) / cell).floor() + 1.0;
                if !c.is_finite() {
                    return None;
                }
                d[k] = c;
            }
            Some(d)
        };
        let mut counts = None;
        while cell.is_finite() {
            match dims_for(cell) {
                Some(d) if d[0] * d[1] * d[2] <= max_cells => {
                    counts = Some(d);
                    break;
                }
                Some(_) => cell *= 1.5,
                None => break,
            }
        }
        let mut dims = [1usize; 3];
        match counts {
            Some(d) => {
                for k in 0..D::N {
                    dims[k] = d[k] as usize;
                }
            }
            None => cell = f64::INFINITY,
        }
        let mut inv_cell = [1.0 / cell; 3];
        let mut wraps = [false; 3];
        for k in 0..D::N {
            if period(k).is_finite() {
                inv_cell[k] = dims[k] as f64 / period(k);
                wraps[k] = true;
            }
        }
        self.grid = Grid {
            lo,
            inv_cell,
            dims,
            wraps,
        };
        let ncells = dims[0] * dims[1] * dims[2];
        self.cell_of.clear();
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for x in &p.pos {
            let c = self.grid.cell_index::<D>(*x);
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(n, 0);
        let mut fill = self.cell_start.clone();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.cell_items[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    fn find_pairs<const PERIODIC: bool>(&mut self, p: &Particles<D>) {
        let dims = self.grid.dims;
        let stencil = half_shell(D::N);
        let ncells = dims[0] * dims[1] * dims[2];
        for c in 0..ncells {
            let (s0, e0) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            if s0 == e0 {
                continue;
            }
            let cc = [
                c % dims[0],
                (c / dims[0]) % dims[1],
                c / (dims[0] * dims[1]),
            ];
            for a in s0..e0 {
                let ia = self.cell_items[a] as usize;
                for b in (a + 1)..e0 {
                    let ib = self.cell_items[b] as usize;
                    self.consider::<PERIODIC>(p, ia, ib);
                }
            }
            for off in &stencil {
                let mut c2 = 0usize;
                let mut stride = 1usize;
                let mut inside = true;
                for k in 0..3 {
                    let mut v = cc[k] as i64 + off[k];
                    if PERIODIC && self.grid.wraps[k] && dims[k] >= 3 {
                        v = v.rem_euclid(dims[k] as i64);
                    }
                    if v < 0 || v >= dims[k] as i64 {
                        inside = false;
                        break;
                    }
                    c2 += v as usize * stride;
                    stride *= dims[k];
                }
                if !inside {
                    continue;
                }
                let (s1, e1) = (
                    self.cell_start[c2] as usize,
                    self.cell_start[c2 + 1] as usize,
                );
                for a in s0..e0 {
                    let ia = self.cell_items[a] as usize;
                    for b in s1..e1 {
                        let ib = self.cell_items[b] as usize;
                        self.consider::<PERIODIC>(p, ia, ib);
                    }
                }
            }
        }
    }

    #[inline]
    fn consider<const PERIODIC: bool>(&mut self, p: &Particles<D>, a: usize, b: usize) {
        if p.flags[a].is_driven() && p.flags[b].is_driven() {
            return;
        }
        let rsum = p.radius[a] + p.radius[b];
        let reach = rsum + self.skin;
        let d = p.pos[a] - p.pos[b];
        let d2 = match &self.periodic {
            Some(pb) if PERIODIC => pb.min_image(d).length_squared(),
            _ => d.length_squared(),
        };
        if d2 < reach * reach {
            let (i, j) = if p.id[a] < p.id[b] { (a, b) } else { (b, a) };
            self.pairs.push(PairEntry {
                i: i as u32,
                j: j as u32,
                history: H::default(),
                state: S::default(),
                normal_force: 0.0,
                // Overlapping now: the next evaluation sets the flag for good; it orders
                // the list (touching first) and carried pairs keep their state.
                touching: d2 < rsum * rsum,
            });
        }
    }
}

/// Uniform grid parameters of the last rebuild.
#[derive(Clone, Copy, Debug, Default)]
struct Grid {
    lo: [f64; 3],
    /// Inverse cell width per axis.
    inv_cell: [f64; 3],
    dims: [usize; 3],
    /// Periodic axes: cell indices and the stencil wrap around.
    wraps: [bool; 3],
}

impl Grid {
    #[inline]
    fn cell_index<D: Dim>(&self, x: D::Vector) -> usize {
        let mut c = 0usize;
        let mut stride = 1usize;
        for k in 0..D::N {
            let v = ((x.component(k) - self.lo[k]) * self.inv_cell[k]).floor();
            let v = if self.wraps[k] {
                // A position slightly outside the box (moved since its wrap) wraps too.
                (v.rem_euclid(self.dims[k] as f64) as usize).min(self.dims[k] - 1)
            } else {
                (v.max(0.0) as usize).min(self.dims[k] - 1)
            };
            c += v * stride;
            stride *= self.dims[k];
        }
        c
    }
}

/// Offsets of the half shell: the neighbour cells whose linear index is larger, so that
/// every unordered pair of adjacent cells is visited once.
fn half_shell(n: usize) -> Vec<[i64; 3]> {
    let mut out = Vec::new();
    let range = |k: usize| if k < n { -1..=1 } else { 0..=0 };
    for dz in range(2) {
        for dy in range(1) {
            for dx in range(0) {
                // Lexicographic order with the highest dimension most significant.
                let key = (dz, dy, dx);
                if key > (0, 0, 0) {
                    out.push([dx, dy, dz]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_terminates_on_any_extent() {
        // Issue 10: an infinite extent made the cell-size loop spin forever. Huge finite
        // extents and radii near f64::MAX now fall back to one cell.
        use crate::particles::ParticleSpec;
        use glam::DVec2;
        for (xs, r) in [
            ([-1e308, 1e308, 0.0], 0.1),
            ([-1e300, 1e300, 0.0], 1e307),
            ([0.0, 1.0, 2.0], 1e308),
        ] {
            let mut p = Particles::<crate::D2>::default();
            for x in xs {
                p.push(&ParticleSpec::new(DVec2::new(x, 0.0), r), 1.0);
            }
            let mut list: NeighborList<crate::D2, (), ()> = NeighborList::new(0.0);
            list.rebuild(&p);
            assert_eq!(list.min_radius(), r);
        }
    }

    #[test]
    fn half_shell_sizes() {
        assert_eq!(half_shell(2).len(), 4);
        assert_eq!(half_shell(3).len(), 13);
    }
}
