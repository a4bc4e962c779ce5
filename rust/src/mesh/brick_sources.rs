//! A brick's sources as the vertex and normal passes read them: the per-brick context, the
//! accumulator slots of its groups, and its sources splat over 4 lanes (balls of one kernel
//! for the ball path, any source for the general path).

use super::grid::Grid;
use crate::field::lanes::F4;
use crate::field::{Field, Kernel, KernelLanes, Profile, Shape, MAX_GROUPS};
use glam::Vec3;

/// What the vertex and normal passes of one brick read: the field, the brick's sources and
/// how they may be summed.
pub(super) struct VertexCtx<'a> {
    pub(super) field: &'a Field,
    pub(super) profiles: &'a [Profile],
    pub(super) colors: &'a [[f32; 3]],
    /// All the brick's sources are in one group: F is their plain sum.
    pub(super) single: bool,
    /// All the brick's sources have this colour.
    pub(super) uniform: Option<[f32; 3]>,
    /// Groups present in the brick, when several.
    pub(super) slots: SlotMap,
    /// The brick's sources as lanes of 4 (one group, balls of one kernel, one colour).
    pub(super) balls: Option<BallLanes<'a>>,
    /// The brick's sources as lanes of 4 for the other bricks with at most [`SLOTS`] groups.
    pub(super) general: Option<&'a [SourceLane]>,
    pub(super) list: &'a [u32],
    pub(super) grid: &'a Grid,
    /// The brick's first lattice point.
    pub(super) g0: [usize; 3],
    pub(super) iso: f32,
}

/// Most groups in a brick whose normals take the 4-lane general path.
pub(super) const SLOTS: usize = 8;

/// Slots for the groups present in a brick (up to [`SLOTS`]) and the blend sets over them.
#[derive(Default, Clone, Copy)]
pub(super) struct SlotMap {
    /// Number of slots in use; 0: too many groups, use the general sampler.
    pub(super) n: usize,
    pub(super) slot: [u8; MAX_GROUPS],
    /// Distinct blend sets restricted to the present groups, as slot masks.
    pub(super) sets: [u8; 16],
    pub(super) nsets: usize,
}

impl SlotMap {
    /// The slots of the groups in `present` (a mask) and the field's blend sets over them.
    pub(super) fn new(field: &Field, present: u32) -> SlotMap {
        let mut m = SlotMap::default();
        if present.count_ones() as usize > SLOTS {
            return m;
        }
        let mut bits = present;
        while bits != 0 {
            let g = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            m.slot[g] = m.n as u8;
            m.n += 1;
        }
        for &set in field.blend_sets() {
            let mut g = set & present;
            if g == 0 {
                continue;
            }
            let mut sm = 0u8;
            while g != 0 {
                sm |= 1 << m.slot[g.trailing_zeros() as usize];
                g &= g - 1;
            }
            if !m.sets[..m.nsets].contains(&sm) {
                if m.nsets == m.sets.len() {
                    m.n = 0; // unusual blend graph: fall back to the general sampler
                    return m;
                }
                m.sets[m.nsets] = sm;
                m.nsets += 1;
            }
        }
        m
    }
}

/// One ball splat over 4 lanes: its centre and kernel constants.
#[derive(Clone, Copy)]
pub(super) struct BallLane {
    pub(super) center: [F4; 3],
    pub(super) kernel: KernelLanes,
}

/// A brick's ball sources with their constants splat over 4 lanes, for the gradient at 4
/// vertices per step (see `normals::compute_normals`).
#[derive(Clone, Copy)]
pub(super) struct BallLanes<'a> {
    pub(super) kind: Kernel,
    pub(super) lanes: &'a [BallLane],
}

impl<'a> BallLanes<'a> {
    /// Lanes when every source of `list` is a ball with the same kernel.
    pub(super) fn new(field: &Field, profiles: &[Profile], list: &[u32], store: &'a mut Vec<BallLane>) -> Option<BallLanes<'a>> {
        let kind = field.sources()[list[0] as usize].kernel;
        if !list.iter().all(|&i| {
            let s = &field.sources()[i as usize];
            s.kernel == kind && matches!(s.shape, Shape::Ball(_))
        }) {
            return None;
        }
        store.clear();
        for &i in list {
            let Shape::Ball(c) = field.sources()[i as usize].shape else { unreachable!() };
            store.push(BallLane { center: [c.x, c.y, c.z].map(F4::splat), kernel: KernelLanes::new(&profiles[i as usize]) });
        }
        Some(BallLanes { kind, lanes: store })
    }
}

/// One source of a brick splat over 4 lanes, for the normals and colours of 4 vertices per
/// step on the general path (capsules, mixed kernels, several groups or colours).
#[derive(Clone, Copy)]
pub(super) struct SourceLane {
    pub(super) kernel: Kernel,
    pub(super) capsule: bool,
    /// Accumulator slot: the source's group's slot in the brick (0 with one group).
    pub(super) slot: usize,
    /// Ball centre or capsule start, capsule axis (b − a) and 1 / |b − a|² (0 if degenerate).
    pub(super) a: [F4; 3],
    pub(super) ab: [F4; 3],
    pub(super) inv_l2: F4,
    pub(super) constants: KernelLanes,
    pub(super) color: [F4; 3],
}

impl SourceLane {
    /// The lanes of the brick's sources (`ctx.list`) into `store`.
    pub(super) fn fill<'a>(ctx: &VertexCtx, store: &'a mut Vec<SourceLane>) -> &'a [SourceLane] {
        store.clear();
        for &i in ctx.list {
            let (s, p) = (&ctx.field.sources()[i as usize], &ctx.profiles[i as usize]);
            let (a, ab, capsule) = match s.shape {
                Shape::Ball(c) => (c, Vec3::ZERO, false),
                Shape::Capsule(a, b) => (a, b - a, true),
            };
            let l2 = ab.length_squared();
            store.push(SourceLane {
                kernel: s.kernel,
                capsule,
                slot: if ctx.single { 0 } else { ctx.slots.slot[s.group as usize] as usize },
                a: a.to_array().map(F4::splat),
                ab: ab.to_array().map(F4::splat),
                inv_l2: F4::splat(if l2 > 0.0 { 1.0 / l2 } else { 0.0 }),
                constants: KernelLanes::new(p),
                color: ctx.colors[i as usize].map(F4::splat),
            });
        }
        store
    }
}
