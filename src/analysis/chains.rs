//! Force chains by the paper's three conditions (section 5).
//!
//! Grains `i`, `j`, `k` belong to one chain when
//! 1. `i`-`j` and `j`-`k` are in contact (listed in the frame's contacts),
//! 2. each of the three has a local pressure `P > threshold` (Eq. 21; 1000 g cm s^-2 in the
//!    paper), and
//! 3. the angle `i`-`j`-`k` at `j` between the lines to the two centres exceeds
//!    `min_angle` (150 degrees in the paper): the centres almost fall on a line.
//!
//! The paper does not say how qualifying triples are joined into chains ("These three
//! conditions are evaluated by a computer algorithm"). Two readings are offered, chosen by
//! [`ChainTopology`]:
//!
//! - [`ChainTopology::Linear`] (default): a chain is a sequence of grains in which every
//!   interior grain is the middle of a qualifying triple with its two chain neighbours. At
//!   each grain, every contact continues at most one other contact: the qualifying pairs of
//!   a grain's contacts are taken straightest first (largest angle; ties by the lower
//!   neighbour indices) as long as neither contact is taken yet, so a Y-junction continues
//!   along its straighter branch and the other branch becomes a chain of its own that ends
//!   at the junction grain. Chains do not branch; they may cross (a grain in the middle of
//!   two straight lines, as in a cross or a dense triangular packing, is a member of both).
//! - [`ChainTopology::Network`]: chains are the connected sets of qualifying triples (two
//!   triples sharing a grain are one chain, union-find). In a dense, strongly loaded bed
//!   these sets percolate into networks of hundreds of grains.
//!
//! The paper's chains are linear: "grains experiencing peak stress often form linear
//! structures"; Fig. 11 averages "the maximal force acting on a grain as a function of its
//! position within the force chain ... The top particle of a chain, corresponding to the
//! maximal y-coordinate, was defined as position 1", and "a force chain is similar to a
//! beam in a framework"; a position along a chain needs a sequence. A grain may belong to
//! several of them: "Particles which are members of one or more force chains experience a
//! significantly larger average force" (section 6), which connected sets cannot express
//! (there every grain is in at most one). Which branch a Y continues along is not in the
//! paper; straightest first is this crate's choice.
//!
//! The length `L` of a chain is its number of grains (the paper: "purely the number of
//! particles belonging to the chain"), so the shortest chain has 3. A linear chain that
//! closes on itself (possible from 13 grains on, since each grain turns it by less than
//! `180 - min_angle` degrees) is a closed chain of as many grains as it has contacts; one
//! that runs through a grain twice (crossing itself, which takes a loop of about ten grains)
//! lists that grain twice and counts it twice in `L`.
//!
//! The result is deterministic and does not depend on the order or orientation of the
//! contact list. Chains are numbered in the order of their lowest member (linear chains
//! that share their lowest member: by their lowest contact `[i, j]`, `i < j`). Members of
//! a network are listed in increasing index; members of a linear chain in their order along
//! the chain, starting from the end with the lower index (a closed chain from its lowest
//! member towards the lower of that member's two chain neighbours).

use crate::dim::{Dim, VectorOps};
use crate::error::ConfigError;
use crate::frame::{Frame, Partner};

use super::pressure::Pressures;

/// How qualifying triples are joined into chains. See the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum ChainTopology {
    /// Non-branching sequences of grains, straightest continuation first; a grain may be a
    /// member of several chains that cross at it. The paper's reading (default): "grains
    /// experiencing peak stress often form linear structures", positions along a chain with
    /// "the top particle of a chain ... defined as position 1" (Fig. 11), "members of one or
    /// more force chains" (section 6).
    #[default]
    Linear,
    /// Connected sets of qualifying triples (union-find): every two triples sharing a grain
    /// are one chain, so chains branch and, in dense beds, percolate.
    Network,
}

impl ChainTopology {
    /// Name as used on command lines and in outputs: `linear` or `network`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Network => "network",
        }
    }

    /// Parses [`Self::name`] (`linear` or `network`); `None` for anything else.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "linear" => Some(Self::Linear),
            "network" => Some(Self::Network),
            _ => None,
        }
    }
}

/// Parameters of the chain criterion.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ChainParams {
    /// Pressure threshold: every member has `P_i > threshold` (force units). Default
    /// 1000 (g cm s^-2, the paper's value).
    pub threshold: f64,
    /// Minimal angle `i`-`j`-`k` in degrees (strict). Default 150.
    pub min_angle_deg: f64,
    /// Whether driven particles (rim, lifters) may be chain members. Default `false`:
    /// chains are made of grains; a chain ending on the wall stops at the last grain.
    pub include_driven: bool,
    /// How triples are joined into chains. Default [`ChainTopology::Linear`].
    pub topology: ChainTopology,
}

impl Default for ChainParams {
    fn default() -> Self {
        Self {
            threshold: 1000.0,
            min_angle_deg: 150.0,
            include_driven: false,
            topology: ChainTopology::Linear,
        }
    }
}

impl ChainParams {
    /// Sets the pressure threshold (force units).
    #[must_use]
    pub fn with_threshold(mut self, threshold: f64) -> Self {
        self.threshold = threshold;
        self
    }
    /// Sets the minimal angle (degrees).
    #[must_use]
    pub fn with_min_angle_deg(mut self, deg: f64) -> Self {
        self.min_angle_deg = deg;
        self
    }
    /// Sets whether driven particles (rim, lifters) may be chain members (default `false`).
    #[must_use]
    pub fn with_include_driven(mut self, include: bool) -> Self {
        self.include_driven = include;
        self
    }
    /// Sets how triples are joined into chains.
    #[must_use]
    pub fn with_topology(mut self, topology: ChainTopology) -> Self {
        self.topology = topology;
        self
    }
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`ConfigError::InvalidParameter`] for a non-finite threshold or an angle outside
    /// `[0, 180]` degrees.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if !self.threshold.is_finite() {
            return Err(ConfigError::InvalidParameter {
                name: "threshold",
                value: self.threshold,
                expected: "a finite pressure",
            });
        }
        if !(0.0..=180.0).contains(&self.min_angle_deg) {
            return Err(ConfigError::InvalidParameter {
                name: "min_angle_deg",
                value: self.min_angle_deg,
                expected: "an angle in [0, 180] degrees",
            });
        }
        Ok(())
    }
}

/// The force chains of one frame. See the [module docs](self).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ForceChains {
    /// Chain index of each particle, `None` outside every chain. A grain where linear
    /// chains cross gets the lowest of their indices.
    pub chain_of: Vec<Option<u32>>,
    /// Members of all chains, chain after chain.
    members: Vec<usize>,
    /// `offsets[c]..offsets[c + 1]` is chain `c`'s slice of `members`.
    offsets: Vec<usize>,
    /// `closed[c]`: chain `c` is a closed linear chain (a ring).
    closed: Vec<bool>,
    /// Contacts `[i, j]` (`i < j`) that join two consecutive members of a chain: what a
    /// picture draws as the chain's segments. Sorted, without duplicates.
    pub segments: Vec<[usize; 2]>,
    topology: ChainTopology,
}

impl ForceChains {
    /// Finds the chains of `frame` given its pressures.
    ///
    /// # Errors
    /// Invalid parameters (see [`ChainParams::validate`]).
    pub fn find<D: Dim>(
        frame: &Frame<D>,
        pressures: &Pressures,
        params: &ChainParams,
    ) -> Result<Self, ConfigError> {
        let mut finder = ChainFinder::new(*params)?;
        let mut out = Self::default();
        finder.find_into(frame, pressures, &mut out);
        Ok(out)
    }

    /// The topology these chains were built with.
    #[must_use]
    pub fn topology(&self) -> ChainTopology {
        self.topology
    }

    /// Number of chains.
    #[must_use]
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// `true` without any chain.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Members of chain `c`: in increasing index for a network, in their order along the
    /// chain for a linear chain (see the [module docs](self)).
    ///
    /// # Panics
    /// If `c >= self.len()`.
    #[must_use]
    pub fn chain(&self, c: usize) -> &[usize] {
        &self.members[self.offsets[c]..self.offsets[c + 1]]
    }

    /// `true` when chain `c` is a closed linear chain (its last member touches its first).
    ///
    /// # Panics
    /// If `c >= self.len()`.
    #[must_use]
    pub fn is_closed(&self, c: usize) -> bool {
        self.closed[c]
    }

    /// Iterates over the chains' member lists.
    pub fn iter(&self) -> impl Iterator<Item = &[usize]> + '_ {
        (0..self.len()).map(move |c| self.chain(c))
    }

    /// Lengths `L` (number of grains) of all chains, in chain order.
    pub fn lengths(&self) -> impl Iterator<Item = usize> + '_ {
        self.offsets.windows(2).map(|w| w[1] - w[0])
    }

    /// `true` when particle `i` is a member of some chain.
    #[must_use]
    pub fn is_member(&self, i: usize) -> bool {
        self.chain_of.get(i).is_some_and(Option::is_some)
    }

    /// Number of particles that belong to at least one chain (a grain where chains cross
    /// counts once).
    #[must_use]
    pub fn member_count(&self) -> usize {
        self.chain_of.iter().filter(|c| c.is_some()).count()
    }

    fn clear(&mut self, n: usize, topology: ChainTopology) {
        self.topology = topology;
        self.chain_of.clear();
        self.chain_of.resize(n, None);
        self.members.clear();
        self.offsets.clear();
        self.offsets.push(0);
        self.closed.clear();
        self.segments.clear();
    }
}

/// "No slot": an unpaired contact end in the linear search.
const NONE: usize = usize::MAX;

/// A reusable chain finder: keeps its scratch buffers between frames.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ChainFinder {
    params: ChainParams,
    cos_max: f64,
    eligible: Vec<bool>,
    /// `adj[adj_start[j]..adj_end[j]]`: eligible contact partners of `j`, sorted, unique.
    adj_start: Vec<usize>,
    adj_end: Vec<usize>,
    adj: Vec<usize>,
    // Network.
    parent: Vec<usize>,
    in_triple: Vec<bool>,
    root_chain: Vec<u32>,
    fill: Vec<usize>,
    sizes: Vec<usize>,
    // Linear: per adjacency slot `s` (the contact of `owner[s]` with `adj[s]`).
    owner: Vec<usize>,
    twin: Vec<usize>,
    pass: Vec<usize>,
    done: Vec<bool>,
    pairs: Vec<(f64, usize, usize)>,
    walk: Vec<usize>,
}

impl ChainFinder {
    /// A finder with validated parameters.
    ///
    /// # Errors
    /// Invalid parameters (see [`ChainParams::validate`]).
    pub fn new(params: ChainParams) -> Result<Self, ConfigError> {
        params.validate()?;
        Ok(Self {
            params,
            cos_max: params.min_angle_deg.to_radians().cos(),
            eligible: Vec::new(),
            adj_start: Vec::new(),
            adj_end: Vec::new(),
            adj: Vec::new(),
            parent: Vec::new(),
            in_triple: Vec::new(),
            root_chain: Vec::new(),
            fill: Vec::new(),
            sizes: Vec::new(),
            owner: Vec::new(),
            twin: Vec::new(),
            pass: Vec::new(),
            done: Vec::new(),
            pairs: Vec::new(),
            walk: Vec::new(),
        })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &ChainParams {
        &self.params
    }

    fn root(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra != rb {
            // Lower index becomes the root: deterministic and order-independent.
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo;
        }
    }

    /// `cos` of the angle `i`-`j`-`k` when it exceeds the minimal angle, else `None`.
    fn straight<D: Dim>(&self, frame: &Frame<D>, i: usize, j: usize, k: usize) -> Option<f64> {
        let rj = frame.positions[j];
        let u = frame.positions[i] - rj;
        let v = frame.positions[k] - rj;
        let norm = (u.length_squared() * v.length_squared()).sqrt();
        if norm == 0.0 {
            return None;
        }
        // angle > min_angle  <=>  cos(angle) < cos(min_angle).
        let dot = u.dot(v);
        (dot < self.cos_max * norm).then(|| dot / norm)
    }

    /// Finds the chains of `frame` into `out`, reusing its allocations.
    pub fn find_into<D: Dim>(
        &mut self,
        frame: &Frame<D>,
        pressures: &Pressures,
        out: &mut ForceChains,
    ) {
        let n = frame.positions.len();
        self.adjacency(frame, pressures);
        out.clear(n, self.params.topology);
        match self.params.topology {
            ChainTopology::Linear => self.linear(frame, out),
            ChainTopology::Network => self.network(frame, out),
        }
    }

    /// Eligible grains and their sorted, de-duplicated contact lists.
    fn adjacency<D: Dim>(&mut self, frame: &Frame<D>, pressures: &Pressures) {
        let n = frame.positions.len();
        let thr = self.params.threshold;
        self.eligible.clear();
        self.eligible.extend((0..n).map(|i| {
            let p = pressures
                .pressure
                .get(i)
                .copied()
                .unwrap_or(f64::NEG_INFINITY);
            let driven = frame.flags.get(i).is_some_and(|f| f.is_driven());
            p > thr && (self.params.include_driven || !driven)
        }));
        // Adjacency (CSR) of eligible particles through particle-particle contacts.
        self.adj_start.clear();
        self.adj_start.resize(n + 1, 0);
        let edges = || {
            frame.contacts.iter().filter_map(|c| match c.b {
                Partner::Particle(j) if c.a < n && j < n && c.a != j => Some((c.a, j)),
                _ => None,
            })
        };
        for (a, b) in edges() {
            if self.eligible[a] && self.eligible[b] {
                self.adj_start[a + 1] += 1;
                self.adj_start[b + 1] += 1;
            }
        }
        for i in 0..n {
            self.adj_start[i + 1] += self.adj_start[i];
        }
        self.adj.clear();
        self.adj.resize(self.adj_start[n], 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.adj_start);
        for (a, b) in edges() {
            if self.eligible[a] && self.eligible[b] {
                self.adj[self.fill[a]] = b;
                self.fill[a] += 1;
                self.adj[self.fill[b]] = a;
                self.fill[b] += 1;
            }
        }
        self.adj_end.clear();
        for j in 0..n {
            let (s, e) = (self.adj_start[j], self.adj_start[j + 1]);
            self.adj[s..e].sort_unstable();
            let mut e2 = s;
            for k in s..e {
                if k == s || self.adj[k] != self.adj[e2 - 1] {
                    self.adj[e2] = self.adj[k];
                    e2 += 1;
                }
            }
            self.adj_end.push(e2);
        }
    }

    /// Connected sets of qualifying triples.
    fn network<D: Dim>(&mut self, frame: &Frame<D>, out: &mut ForceChains) {
        let n = frame.positions.len();
        self.parent.clear();
        self.parent.extend(0..n);
        self.in_triple.clear();
        self.in_triple.resize(n, false);
        for j in 0..n {
            let (s, e) = (self.adj_start[j], self.adj_end[j]);
            for x in s..e {
                for y in (x + 1)..e {
                    let (i, k) = (self.adj[x], self.adj[y]);
                    if self.straight(frame, i, j, k).is_some() {
                        self.union(i, j);
                        self.union(j, k);
                        self.in_triple[i] = true;
                        self.in_triple[j] = true;
                        self.in_triple[k] = true;
                        out.segments.push([i.min(j), i.max(j)]);
                        out.segments.push([j.min(k), j.max(k)]);
                    }
                }
            }
        }
        out.segments.sort_unstable();
        out.segments.dedup();
        // Number chains by their lowest member (the union-find root is the lowest index).
        self.root_chain.clear();
        self.root_chain.resize(n, u32::MAX);
        let mut count = 0u32;
        self.sizes.clear();
        for i in 0..n {
            if !self.in_triple[i] {
                continue;
            }
            let r = self.root(i);
            if self.root_chain[r] == u32::MAX {
                self.root_chain[r] = count;
                count += 1;
                self.sizes.push(0);
            }
            let c = self.root_chain[r];
            out.chain_of[i] = Some(c);
            self.sizes[c as usize] += 1;
        }
        for s in &self.sizes {
            out.offsets
                .push(out.offsets.last().copied().unwrap_or(0) + s);
            out.closed.push(false);
        }
        out.members.resize(*out.offsets.last().unwrap_or(&0), 0);
        // Reuse `fill` as the write cursor of each chain.
        self.fill.clear();
        self.fill
            .extend_from_slice(&out.offsets[..out.offsets.len() - 1]);
        for (i, c) in out.chain_of.iter().enumerate() {
            if let Some(c) = c {
                out.members[self.fill[*c as usize]] = i;
                self.fill[*c as usize] += 1;
            }
        }
    }

    /// Slot of `j` in the contact list of `i` (both eligible and in contact).
    fn slot(&self, i: usize, j: usize) -> usize {
        let (s, e) = (self.adj_start[i], self.adj_end[i]);
        s + self.adj[s..e]
            .binary_search(&j)
            .expect("contact lists are symmetric")
    }

    /// Follows the chain from slot `start` (the contact of `owner[start]` towards
    /// `adj[start]`), pushing every traversed slot onto `walk`. Returns `true` when the
    /// walk comes back to `start` (a closed chain).
    fn follow(&mut self, start: usize) -> bool {
        let mut s = start;
        loop {
            self.walk.push(s);
            // Arriving at `adj[s]` through its slot `twin[s]`: continue through its partner.
            let next = self.pass[self.twin[s]];
            if next == NONE {
                return false;
            }
            if next == start {
                return true;
            }
            s = next;
        }
    }

    /// Non-branching chains, straightest continuation first.
    fn linear<D: Dim>(&mut self, frame: &Frame<D>, out: &mut ForceChains) {
        let n = frame.positions.len();
        let slots = self.adj.len();
        self.owner.clear();
        self.owner.resize(slots, 0);
        self.pass.clear();
        self.pass.resize(slots, NONE);
        self.done.clear();
        self.done.resize(slots, false);
        for j in 0..n {
            for s in self.adj_start[j]..self.adj_end[j] {
                self.owner[s] = j;
            }
        }
        self.twin.clear();
        self.twin.resize(slots, NONE);
        for j in 0..n {
            for s in self.adj_start[j]..self.adj_end[j] {
                self.twin[s] = self.slot(self.adj[s], j);
            }
        }
        // At each grain, pair its contacts into straight passages, straightest first.
        for j in 0..n {
            let (s, e) = (self.adj_start[j], self.adj_end[j]);
            self.pairs.clear();
            for x in s..e {
                for y in (x + 1)..e {
                    if let Some(cos) = self.straight(frame, self.adj[x], j, self.adj[y]) {
                        self.pairs.push((cos, x, y));
                    }
                }
            }
            // Most negative cosine = largest angle first; slots are in neighbour-index
            // order, so ties go to the lower neighbour indices.
            self.pairs
                .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
            for &(_, x, y) in &self.pairs {
                if self.pass[x] == NONE && self.pass[y] == NONE {
                    self.pass[x] = y;
                    self.pass[y] = x;
                }
            }
        }
        // A contact is a chain segment when one of its ends continues it.
        let is_segment = |f: &Self, s: usize| f.pass[s] != NONE || f.pass[f.twin[s]] != NONE;
        let mut count = 0u32;
        for j in 0..n {
            for s0 in self.adj_start[j]..self.adj_end[j] {
                if self.adj[s0] < j || !is_segment(self, s0) {
                    continue;
                }
                out.segments.push([j, self.adj[s0]]);
                if self.done[s0] {
                    continue;
                }
                // Walk backwards from s0 to one end, then forwards along the whole chain.
                self.walk.clear();
                let closed = self.follow(self.twin[s0]);
                if !closed {
                    let last = *self.walk.last().expect("the walk has its first slot");
                    self.walk.clear();
                    self.follow(self.twin[last]);
                }
                let first = out.members.len();
                for &s in &self.walk {
                    out.members.push(self.owner[s]);
                }
                for k in 0..self.walk.len() {
                    let s = self.walk[k];
                    self.done[s] = true;
                    self.done[self.twin[s]] = true;
                }
                let chain = &mut out.members[first..];
                if closed {
                    // Start at the lowest member, towards its lower chain neighbour.
                    let m = (0..chain.len()).min_by_key(|&k| chain[k]).unwrap_or(0);
                    chain.rotate_left(m);
                    if chain.len() > 2 && chain[chain.len() - 1] < chain[1] {
                        chain[1..].reverse();
                    }
                } else {
                    let end = self.adj[*self.walk.last().expect("non-empty walk")];
                    out.members.push(end);
                    let chain = &mut out.members[first..];
                    // From the end with the lower index (both ends the same grain: the
                    // lexicographically smaller direction).
                    let rev = chain.iter().rev();
                    if rev.lt(chain.iter()) {
                        chain.reverse();
                    }
                }
                for &i in &out.members[first..] {
                    out.chain_of[i].get_or_insert(count);
                }
                out.offsets.push(out.members.len());
                out.closed.push(closed);
                count += 1;
            }
        }
    }
}
