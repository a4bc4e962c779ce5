//! Mesh quality and topology of the sparse marching cubes: closed, manifold, outward, the
//! right shape, separate feet, reported overflow, no allocation in steady state.

use glam::Vec3;
use proptest::prelude::*;
use skeg::field::{Field, Kernel, Source};
use skeg::mesh::{MeshBuffers, MeshSettings, Mesher, Resolution};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

// ---- allocation counter (only counts on a thread that asked for it) ----

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    ALLOCS.load(Ordering::Relaxed) - before
}

// ---- helpers ----

fn polygonize(field: &Field, settings: MeshSettings) -> MeshBuffers {
    let mut out = MeshBuffers::new(400_000, 800_000).unwrap();
    let stats = Mesher::new().polygonize(field, &settings, &mut out).unwrap();
    assert!(!stats.overflow);
    out
}

fn p(m: &MeshBuffers, i: u32) -> Vec3 {
    Vec3::from(m.position(i as usize))
}

/// Connected components (by shared vertices) with their V, E, F counts, and defects.
#[derive(Debug, Default)]
struct Topology {
    /// Edges not shared by exactly two triangles (as opposite directed edges).
    bad_edges: usize,
    /// Triangles with a repeated index or (near) zero area.
    degenerate: usize,
    /// (vertices, edges, faces) per component.
    components: Vec<(usize, usize, usize)>,
    /// Vertices used by no triangle.
    unused_vertices: usize,
}

impl Topology {
    fn euler(&self) -> Vec<i64> {
        self.components.iter().map(|&(v, e, f)| v as i64 - e as i64 + f as i64).collect()
    }
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

fn topology(m: &MeshBuffers, min_area: f32) -> Topology {
    // A mesh made in parts numbers its vertices over the whole capacity.
    let nv = if m.part_count() > 1 { m.max_vertices() } else { m.vertex_count() };
    let mut t = Topology::default();
    let mut directed: HashMap<(u32, u32), i32> = HashMap::new();
    let mut parent: Vec<u32> = (0..nv as u32).collect();
    let mut used = vec![false; nv];
    for [a, b, c] in m.triangles() {
        let area = (p(m, b) - p(m, a)).cross(p(m, c) - p(m, a)).length() * 0.5;
        if a == b || b == c || a == c || area <= min_area {
            t.degenerate += 1;
        }
        for (x, y) in [(a, b), (b, c), (c, a)] {
            *directed.entry((x, y)).or_default() += 1;
            let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
            parent[rx as usize] = ry;
            used[x as usize] = true;
        }
    }
    // A closed, consistently wound manifold: each directed edge once, its reverse once.
    let mut undirected: HashMap<(u32, u32), u32> = HashMap::new();
    for (&(x, y), &n) in &directed {
        if n != 1 || directed.get(&(y, x)) != Some(&1) {
            t.bad_edges += 1;
        }
        undirected.insert((x.min(y), x.max(y)), find(&mut parent, x));
    }
    let mut comp: HashMap<u32, (usize, usize, usize)> = HashMap::new();
    let made = (0..m.part_count()).flat_map(|q| {
        let r = m.part(q);
        r.first_vertex as u32..(r.first_vertex + r.vertices) as u32
    });
    for v in made {
        if used[v as usize] {
            comp.entry(find(&mut parent, v)).or_default().0 += 1;
        } else {
            t.unused_vertices += 1;
        }
    }
    for (_, r) in undirected {
        comp.get_mut(&r).unwrap().1 += 1;
    }
    for [a, _, _] in m.triangles() {
        comp.get_mut(&find(&mut parent, a)).unwrap().2 += 1;
    }
    t.components = comp.into_values().collect();
    t
}

fn volume_area(m: &MeshBuffers) -> (f64, f64) {
    let (mut vol, mut area) = (0.0f64, 0.0f64);
    for [a, b, c] in m.triangles() {
        let (a, b, c) = (p(m, a).as_dvec3(), p(m, b).as_dvec3(), p(m, c).as_dvec3());
        vol += a.dot(b.cross(c)) / 6.0;
        area += (b - a).cross(c - a).length() / 2.0;
    }
    (vol, area)
}

fn assert_closed_spheres(m: &MeshBuffers, h: f32, components: usize) {
    let t = topology(m, 1e-10 * h * h);
    assert_eq!(t.bad_edges, 0, "{t:?}");
    assert_eq!(t.degenerate, 0, "{t:?}");
    assert_eq!(t.unused_vertices, 0, "{t:?}");
    assert_eq!(t.euler(), vec![2; components], "{t:?}");
}

/// The iso radius of a lone polynomial ball: (1 − d²/R²)³ s = iso.
fn poly_radius(strength: f32, radius: f32, iso: f32) -> f32 {
    radius * (1.0 - (iso / strength).powf(1.0 / 3.0)).sqrt()
}

// ---- tests ----

#[test]
fn single_ball_matches_analytic_sphere_volume_and_area() {
    let mut f = Field::new();
    f.add(Source::ball(Vec3::new(0.13, -0.07, 0.21), 1.0, 1.0)).unwrap();
    let r = poly_radius(1.0, 1.0, 0.5) as f64;
    let h = r as f32 / 40.0;
    let m = polygonize(&f, MeshSettings::new(0.5, Resolution::CellSize(h)));
    assert_closed_spheres(&m, h, 1);
    let (vol, area) = volume_area(&m);
    let (v0, a0) = (4.0 / 3.0 * std::f64::consts::PI * r.powi(3), 4.0 * std::f64::consts::PI * r * r);
    assert!((vol / v0 - 1.0).abs() < 0.01, "volume {vol} vs {v0}");
    assert!((area / a0 - 1.0).abs() < 0.01, "area {area} vs {a0}");
    assert!(vol > 0.0, "outward winding gives a positive volume");
}

#[test]
fn three_and_seed_kernels_give_spheres_of_the_analytic_radius() {
    // three: s/(ε + d²) − subtract = iso  →  d² = s/(iso + subtract) − ε.
    let mut f = Field::new();
    f.add(Source::three_ball(Vec3::new(0.5, 0.5, 0.5), 0.5, 12.0)).unwrap();
    let r = (0.5f64 / 92.0 - 1e-6).sqrt();
    let h = r as f32 / 30.0;
    let m = polygonize(&f, MeshSettings::new(80.0, Resolution::CellSize(h)));
    assert_closed_spheres(&m, h, 1);
    let (vol, _) = volume_area(&m);
    assert!((vol / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3)) - 1.0).abs() < 0.01);
    // seed: s/d² = iso → d = sqrt(s/iso).
    let mut f = Field::new();
    f.add(Source { kernel: Kernel::InverseSquare, ..Source::ball(Vec3::ZERO, 0.125, 1.0) }).unwrap();
    let r = 0.5f64;
    let h = 1.0 / 60.0;
    let m = polygonize(&f, MeshSettings::new(0.5, Resolution::CellSize(h)));
    assert_closed_spheres(&m, h, 1);
    let (vol, _) = volume_area(&m);
    assert!((vol / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3)) - 1.0).abs() < 0.01, "{vol}");
}

#[test]
fn normals_are_outward_and_match_the_mesh_and_the_analytic_gradient() {
    let mut f = Field::new();
    f.add(Source::ball(Vec3::new(-0.3, 0.0, 0.0), 1.0, 0.8)).unwrap();
    f.add(Source::capsule(Vec3::new(0.1, -0.2, 0.0), Vec3::new(0.4, 0.3, 0.1), 0.9, 0.5)).unwrap();
    f.add(Source::ball(Vec3::new(0.0, 0.35, 0.0), -0.5, 0.3)).unwrap();
    let h = 0.01;
    let m = polygonize(&f, MeshSettings::new(0.4, Resolution::CellSize(h)));
    let t = topology(&m, 0.0);
    assert_eq!(t.bad_edges, 0);
    // Area-weighted face normals per vertex.
    let mut acc = vec![Vec3::ZERO; m.vertex_count()];
    for [a, b, c] in m.triangles() {
        let n = (p(&m, b) - p(&m, a)).cross(p(&m, c) - p(&m, a));
        for v in [a, b, c] {
            acc[v as usize] += n;
        }
    }
    let mut worst_fd = 0.0f32;
    let mut angles = Vec::new();
    for (i, face) in acc.iter().enumerate() {
        let n = Vec3::from(m.normal(i));
        assert!((n.length() - 1.0).abs() < 1e-4);
        angles.push(n.angle_between(face.normalize()).to_degrees());
        // Against a central finite difference of the field itself.
        let x = p(&m, i as u32);
        let e = 1e-3;
        let fd = -Vec3::new(
            f.value(x + Vec3::X * e) - f.value(x - Vec3::X * e),
            f.value(x + Vec3::Y * e) - f.value(x - Vec3::Y * e),
            f.value(x + Vec3::Z * e) - f.value(x - Vec3::Z * e),
        );
        worst_fd = worst_fd.max(n.angle_between(fd.normalize()).to_degrees());
    }
    angles.sort_by(f32::total_cmp);
    let median = angles[angles.len() / 2];
    let p99 = angles[angles.len() * 99 / 100];
    assert!(median < 2.0 && p99 < 10.0, "mesh vs analytic normals: median {median}°, p99 {p99}°");
    assert!(worst_fd < 3.0, "analytic vs finite-difference gradient: {worst_fd}°");
}

#[test]
fn normals_and_colours_equal_the_field_sample_with_groups_capsules_and_colours() {
    // Capsules and balls of all three kernels in three groups (0 and 1 blend, 2 apart), each
    // source its own colour: every vertex's normal and colour must be the field's own
    // (`Field::sample`), whichever per-brick path made them.
    let mut f = Field::with_groups(&["body", "arm", "foot"]).unwrap();
    f.set_blend(0, 1).unwrap();
    let red = [0.9, 0.1, 0.1];
    f.add(Source::capsule(Vec3::new(-0.2, -0.1, 0.0), Vec3::new(0.2, 0.1, 0.05), 1.0, 0.35).with_color(red)).unwrap();
    f.add(Source::ball(Vec3::new(0.0, 0.25, 0.0), 0.8, 0.3).with_color([0.1, 0.8, 0.2])).unwrap();
    f.add(Source { kernel: Kernel::InverseSquare, ..Source::ball(Vec3::new(0.25, -0.05, 0.1), 0.02, 0.3) }.in_group(1).with_color([0.2, 0.3, 0.9])).unwrap();
    f.add(Source::capsule(Vec3::new(0.3, 0.0, -0.1), Vec3::new(0.45, 0.2, -0.1), 0.9, 0.25).in_group(1)).unwrap();
    f.add(Source::three_ball(Vec3::new(-0.1, -0.35, 0.0), 0.02, 0.3).in_group(2).with_color([0.9, 0.7, 0.1])).unwrap();
    f.add(Source::capsule(Vec3::new(0.05, -0.38, -0.05), Vec3::new(0.15, -0.38, 0.1), 1.0, 0.2).in_group(2)).unwrap();
    assert_vertices_follow_the_field(&f, 0.5, 0.01, 2000);
}

#[test]
fn normals_and_colours_equal_the_field_sample_past_eight_groups_in_a_brick() {
    // Ten groups in a ring, each blending with the next: more than the per-brick slots, so
    // the bricks there take the vertex-by-vertex path.
    let names: Vec<String> = (0..10).map(|g| format!("g{g}")).collect();
    let mut f = Field::with_groups(&names.iter().map(String::as_str).collect::<Vec<_>>()).unwrap();
    for g in 0..10u8 {
        f.set_blend(g, (g + 1) % 10).unwrap();
        let a = g as f32 * std::f32::consts::TAU / 10.0;
        let c = Vec3::new(a.cos(), a.sin(), 0.0) * 0.05;
        f.add(Source::ball(c, 1.0, 0.12).in_group(g).with_color([g as f32 / 10.0, 0.5, 1.0 - g as f32 / 10.0])).unwrap();
    }
    assert_vertices_follow_the_field(&f, 0.4, 0.01, 500);
}

/// Every vertex's normal is −∇F/|∇F| and its colour the field's, both from `Field::sample`.
fn assert_vertices_follow_the_field(f: &Field, iso: f32, h: f32, min_vertices: usize) {
    let m = polygonize(f, MeshSettings::new(iso, Resolution::CellSize(h)));
    assert!(m.vertex_count() > min_vertices, "a real surface: {} vertices", m.vertex_count());
    let (mut worst_angle, mut worst_color) = (0.0f32, 0.0f32);
    let mut colours = std::collections::HashSet::new();
    for i in 0..m.vertex_count() {
        let s = f.sample(Vec3::from(m.position(i)));
        let n = Vec3::from(m.normal(i));
        worst_angle = worst_angle.max(n.angle_between(-s.gradient).to_degrees());
        let c = Vec3::from_slice(&m.colors()[3 * i..3 * i + 3]);
        worst_color = worst_color.max((c - Vec3::from(s.color)).abs().max_element());
        colours.insert([c.x, c.y, c.z].map(|x| (x * 20.0).round() as i32));
    }
    assert!(worst_angle < 0.05, "normal vs the field's gradient: {worst_angle}°");
    assert!(worst_color < 1e-4, "colour vs the field's: {worst_color}");
    assert!(colours.len() > 10, "colours blend across sources: {} distinct", colours.len());
}

#[test]
fn feet_in_different_groups_pressed_together_stay_two_components() {
    // Two feet 0.24 apart with support radius 0.25: their surfaces (radius ≈ 0.11) leave a
    // gap, but the supports overlap, so summed fields would bridge them.
    let feet = |groups: bool| {
        let mut f = Field::with_groups(&["footL", "footR"]).unwrap();
        let g = if groups { 1 } else { 0 };
        f.add(Source::capsule(Vec3::new(-0.12, 0.0, -0.1), Vec3::new(-0.12, 0.0, 0.15), 1.0, 0.25)).unwrap();
        f.add(Source::capsule(Vec3::new(0.12, 0.0, -0.1), Vec3::new(0.12, 0.0, 0.15), 1.0, 0.25).in_group(g)).unwrap();
        let h = 0.01;
        let m = polygonize(&f, MeshSettings::new(0.5, Resolution::CellSize(h)));
        let t = topology(&m, 1e-10 * h * h);
        assert_eq!((t.bad_edges, t.degenerate), (0, 0));
        t.euler()
    };
    assert_eq!(feet(true), vec![2, 2], "separate groups: two closed feet");
    assert_eq!(feet(false), vec![2], "one group: the feet fuse (the seed's flaw)");
}

#[test]
fn overflow_is_reported_and_output_stays_valid() {
    let mut f = Field::new();
    f.add(Source::ball(Vec3::ZERO, 1.0, 1.0)).unwrap();
    let settings = MeshSettings::new(0.5, Resolution::CellSize(0.02));
    let mut mesher = Mesher::new();
    let mut big = MeshBuffers::new(100_000, 200_000).unwrap();
    let full = mesher.polygonize(&f, &settings, &mut big).unwrap();
    assert!(!full.overflow && full.triangles > 2000);
    for (mv, mt) in [(full.vertices / 2, 1_000_000), (1_000_000, full.triangles / 3)] {
        let mut small = MeshBuffers::new(mv, mt).unwrap();
        let s = mesher.polygonize(&f, &settings, &mut small).unwrap();
        assert!(s.overflow && small.overflow());
        assert!(s.vertices <= mv && s.triangles <= mt);
        assert!(s.triangles > 0);
        assert!(small.triangles().all(|t| t.iter().all(|&v| (v as usize) < s.vertices)), "indices stay in range");
        // In 3 parts on threads: each part stops at its own capacity; every index points at a
        // vertex made this frame (its part's, or the part below's on a seam), none degenerate.
        let s = polygonize_in_parts(&mut mesher, &f, &settings, &mut small, 3);
        assert!(s.overflow && small.overflow() && s.triangles > 0);
        let made = |v: u32| (0..3).any(|q| (small.part(q).first_vertex..small.part(q).first_vertex + small.part(q).vertices).contains(&(v as usize)));
        assert!(small.triangles().all(|t| t.iter().all(|&v| made(v)) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]), "indices stay in range");
    }
}

#[test]
fn steady_state_polygonize_allocates_nothing() {
    let mut f = Field::with_groups(&["a", "b"]).unwrap();
    f.set_blend(0, 1).unwrap();
    let mut mesher = Mesher::new();
    let mut out = MeshBuffers::new(100_000, 200_000).unwrap();
    let settings = MeshSettings::new(0.5, Resolution::CellSize(0.02));
    let frame = |f: &mut Field, t: f32| {
        f.clear();
        for i in 0..12 {
            let a = i as f32 * 0.7 + t;
            f.add(Source::ball(Vec3::new(a.sin() * 0.4, (a * 1.3).cos() * 0.3, 0.1 * i as f32 - 0.5), 1.0, 0.3).in_group(i % 2)).unwrap();
        }
        f.add(Source::capsule(Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.5, 0.1, 0.0), 0.8, 0.2)).unwrap();
    };
    for w in 0..3 {
        frame(&mut f, w as f32 * 0.1);
        mesher.polygonize(&f, &settings, &mut out).unwrap();
    }
    let ptr = out.positions().as_ptr();
    let mut tris = 0;
    let n = allocations_during(|| {
        for w in 0..10 {
            frame(&mut f, 0.2 + w as f32 * 0.01);
            tris += mesher.polygonize(&f, &settings, &mut out).unwrap().triangles;
        }
    });
    assert!(tris > 10_000);
    assert_eq!(n, 0, "allocations in 10 steady-state frames");
    assert_eq!(out.positions().as_ptr(), ptr);

    // A frame made in 3 parts (run here one after the other; threads are the caller's).
    let in_parts = |mesher: &mut Mesher, f: &Field, out: &mut MeshBuffers| {
        assert_eq!(mesher.begin(f, &settings, out, 3).unwrap(), 3);
        for job in mesher.jobs(f, out) {
            job.run();
        }
        let stats = mesher.finish(out);
        assert!(stats.seam_welds > 0);
        stats.triangles
    };
    for w in 0..3 {
        frame(&mut f, w as f32 * 0.1);
        in_parts(&mut mesher, &f, &mut out);
    }
    let mut tris = 0;
    let n = allocations_during(|| {
        for w in 0..10 {
            frame(&mut f, 0.2 + w as f32 * 0.01);
            tris += in_parts(&mut mesher, &f, &mut out);
        }
    });
    assert!(tris > 10_000);
    assert_eq!(n, 0, "allocations in 10 steady-state frames made in parts");
}

#[test]
fn sparse_output_equals_a_dense_scan_of_the_same_grid() {
    // Bricks skipped by the interval bound must never hold surface: compare with every cell.
    let mut f = Field::with_groups(&["a", "b"]).unwrap();
    f.add(Source::ball(Vec3::new(0.0, 0.0, 0.0), 1.0, 0.5)).unwrap();
    f.add(Source::ball(Vec3::new(0.45, 0.1, 0.0), 1.0, 0.4).in_group(1)).unwrap();
    f.add(Source::capsule(Vec3::new(-0.3, -0.3, 0.1), Vec3::new(0.3, -0.35, 0.0), 0.7, 0.3)).unwrap();
    f.add(Source::ball(Vec3::new(0.0, 0.15, 0.0), -0.6, 0.2)).unwrap();
    assert_sparse_equals_dense(&f, 0.3, 0.02);
}

#[test]
fn bricks_that_copy_their_lower_faces_still_equal_a_dense_scan() {
    // One group: each brick takes F on its lower z and y faces from the bricks below
    // (evaluated this frame) instead of evaluating those points again.
    let mut f = Field::new();
    for i in 0..8 {
        let a = i as f32 * 0.6;
        f.add(Source::three_ball(Vec3::new(0.3 * a.cos(), 0.2 * (1.3 * a).sin(), 0.3 * a.sin()), 0.05, 1.0)).unwrap();
    }
    let stats = assert_sparse_equals_dense(&f, 2.0, 0.012);
    assert!(stats.faces_copied >= stats.bricks_evaluated, "{} faces copied in {} bricks", stats.faces_copied, stats.bricks_evaluated);
    assert!(stats.faces_copied <= 2 * stats.bricks_evaluated);
}

/// Polygonises `f` and checks its triangle count against a scan of every cell of the grid
/// with `Field::value`, and that the mesh is closed.
fn assert_sparse_equals_dense(f: &Field, iso: f32, h: f32) -> skeg::mesh::MeshStats {
    let mut m = MeshBuffers::new(400_000, 800_000).unwrap();
    let stats = Mesher::new().polygonize(f, &MeshSettings::new(iso, Resolution::CellSize(h)), &mut m).unwrap();
    assert!(!stats.overflow && stats.triangles > 1000, "{stats:?}");
    let (lo, hi) = f.sources().iter().filter(|s| s.strength > 0.0).map(|s| s.support_bounds()).fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), (c, d)| (a.min(c), b.max(d)));
    let o = ((lo / h).floor() - Vec3::ONE) * h;
    let n = (((hi / h).ceil() + Vec3::ONE) * h - o) / h;
    let n = n.round().as_uvec3();
    let table = skeg::mesh::tables::case_table();
    let mut dense = 0usize;
    let value = |i: u32, j: u32, k: u32| f.value(o + Vec3::new(i as f32, j as f32, k as f32) * h);
    for k in 0..n.z {
        for j in 0..n.y {
            for i in 0..n.x {
                let mut case = 0;
                for c in 0..8u32 {
                    if value(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)) > iso {
                        case |= 1 << c;
                    }
                }
                dense += table.tri_count[case] as usize;
            }
        }
    }
    let diff = (dense as i64 - m.triangle_count() as i64).abs();
    assert!(diff <= 4, "dense {dense} vs sparse {}", m.triangle_count());
    assert_closed_spheres(&m, h, topology(&m, 0.0).components.len());
    stats
}

#[test]
fn every_crossed_edge_has_one_vertex_across_brick_faces() {
    // A body spanning many 7³-cell bricks: no two vertices at the same place (each brick
    // takes its lower faces' vertices from the neighbour below), every vertex in a triangle.
    let mut f = Field::new();
    for i in 0..12 {
        let a = i as f32 * 0.52;
        f.add(Source::ball(Vec3::new(0.5 * a.cos(), 0.3 * (1.7 * a).sin(), 0.5 * a.sin()), 1.0, 0.35)).unwrap();
    }
    let m = polygonize(&f, MeshSettings::new(0.5, Resolution::CellSize(0.011)));
    assert!(m.vertex_count() > 20_000, "{} vertices", m.vertex_count());
    let mut seen = HashMap::new();
    for i in 0..m.vertex_count() {
        let key = m.position(i).map(f32::to_bits);
        assert!(seen.insert(key, i).is_none(), "vertex {i} duplicates vertex {} at {:?}", seen[&key], m.position(i));
    }
    let mut used = vec![false; m.vertex_count()];
    for t in m.triangles() {
        for v in t {
            used[v as usize] = true;
        }
    }
    assert_eq!(used.iter().filter(|&&u| !u).count(), 0, "vertices in no triangle");
}

#[test]
fn a_reused_mesher_gives_what_a_fresh_one_gives() {
    // Face planes and their stamps carry over between frames: a stale slot must never be
    // taken. Mesh a large body, then smaller and shifted ones, with one mesher.
    let mut reused = Mesher::new();
    let mut out = MeshBuffers::new(400_000, 800_000).unwrap();
    for frame in 0..6 {
        let mut f = Field::new();
        let n = 12 - 2 * frame;
        for i in 0..n {
            let a = i as f32 * 0.7 + frame as f32 * 0.31;
            f.add(Source::ball(Vec3::new(0.4 * a.cos(), 0.1 * frame as f32, 0.4 * a.sin()), 1.0, 0.3)).unwrap();
        }
        let settings = MeshSettings::new(0.5, Resolution::CellSize(0.013));
        reused.polygonize(&f, &settings, &mut out).unwrap();
        let fresh = polygonize(&f, settings);
        // The buffers have full capacity length: compare what this frame wrote.
        let (nv, nt) = (3 * fresh.vertex_count(), 3 * fresh.triangle_count());
        assert!(nt > 3_000, "frame {frame}: {nt} indices");
        assert_eq!((out.vertex_count(), out.triangle_count()), (fresh.vertex_count(), fresh.triangle_count()), "frame {frame}");
        assert!(out.indices()[..nt] == fresh.indices()[..nt], "frame {frame}: indices differ");
        assert!(out.positions()[..nv] == fresh.positions()[..nv], "frame {frame}: positions differ");
        assert!(out.normals()[..nv] == fresh.normals()[..nv], "frame {frame}: normals differ");
    }
}

/// Makes `field` in `n` parts on `n` threads.
fn polygonize_in_parts(mesher: &mut Mesher, field: &Field, settings: &MeshSettings, out: &mut MeshBuffers, n: usize) -> skeg::mesh::MeshStats {
    let parts = mesher.begin(field, settings, out, n).unwrap();
    assert_eq!(parts, n);
    std::thread::scope(|s| {
        for job in mesher.jobs(field, out) {
            s.spawn(move || job.run());
        }
    });
    mesher.finish(out)
}

/// Each corner of each triangle as (position, normal, colour) bits, triangles rotated to
/// start at their least corner, sorted.
fn corner_bits(m: &MeshBuffers) -> Vec<[[u32; 9]; 3]> {
    let corner = |v: u32| {
        let v = v as usize;
        let (c, n, q) = (m.position(v), m.normal(v), &m.colors()[3 * v..3 * v + 3]);
        [c[0], c[1], c[2], n[0], n[1], n[2], q[0], q[1], q[2]].map(f32::to_bits)
    };
    let mut tris: Vec<[[u32; 9]; 3]> = m
        .triangles()
        .map(|t| {
            let mut c = t.map(corner);
            let first = (0..3).min_by_key(|&i| c[i]).unwrap();
            c.rotate_left(first);
            c
        })
        .collect();
    tris.sort_unstable();
    tris
}

#[test]
fn a_frame_made_in_parts_on_threads_equals_one_made_whole() {
    // 30 balls of the three.js kernel, and a body with capsules, groups that do not blend,
    // colours and a negative source: the same triangles, normals and colours, closed across
    // the slabs (every seam vertex welded to the one below: no more open edges than the
    // whole mesh has).
    // The three.js example's scene (bench/scene.ts) at time 1.
    let mut balls = Field::new();
    let strength = 1.2 / ((30f32.sqrt() - 1.0) / 4.0 + 1.0);
    for i in 0..30 {
        let (fi, time) = (i as f32, 1.0f32);
        let c = Vec3::new(
            (fi + 1.26 * time * (1.03 + 0.5 * (0.21 * fi).cos())).sin() * 0.27 + 0.5,
            (fi + 1.12 * time * (1.22 + 0.1424 * fi).cos()).cos().abs() * 0.77,
            (fi + 1.32 * time * 0.1 * (0.92 + 0.53 * fi).sin()).cos() * 0.27 + 0.5,
        );
        balls.add(Source::three_ball(c, strength, 12.0)).unwrap();
    }
    let three = |res: u32| MeshSettings { iso: 80.0, resolution: Resolution::Cells(res - 3), bounds: Some((Vec3::splat(1.0 / res as f32), Vec3::splat((res - 2) as f32 / res as f32))) };
    let mut body = Field::with_groups(&["body", "left", "right"]).unwrap();
    body.add(Source::capsule(Vec3::new(0.0, -0.3, 0.0), Vec3::new(0.0, 0.35, 0.05), 1.0, 0.35)).unwrap();
    body.add(Source::ball(Vec3::new(-0.09, -0.55, 0.05), 1.0, 0.2).in_group(1)).unwrap();
    body.add(Source::ball(Vec3::new(0.09, -0.55, 0.05), 1.0, 0.2).in_group(2)).unwrap();
    body.add(Source::ball(Vec3::new(0.0, 0.1, 0.3), -0.4, 0.15)).unwrap();
    body.set_blend(0, 1).unwrap();
    body.set_blend(0, 2).unwrap();
    for (name, field, settings) in [
        ("balls 64", &balls, three(64)),
        ("balls 128", &balls, three(128)),
        ("body", &body, MeshSettings::new(0.5, Resolution::CellSize(0.012))),
    ] {
        let whole = polygonize(field, settings);
        let expected = corner_bits(&whole);
        // The balls' box cuts the surface at its floor: those edges are open in both.
        let open = topology(&whole, 0.0).bad_edges;
        assert_eq!(open == 0, name == "body", "{name}: {open} open edges");
        assert!(expected.len() > 5_000, "{name}: {} triangles", expected.len());
        let mut mesher = Mesher::new();
        let mut out = MeshBuffers::new(400_000, 800_000).unwrap();
        for n in [2, 3, 4, 2] {
            let stats = polygonize_in_parts(&mut mesher, field, &settings, &mut out, n);
            assert!(!stats.overflow, "{name} in {n}");
            assert_eq!(out.part_count(), n);
            assert_eq!(stats.triangles, whole.triangle_count(), "{name} in {n} parts");
            assert!(stats.seam_welds > 0, "{name} in {n}: the surface crosses the slabs");
            assert_eq!(stats.vertices, whole.vertex_count() + stats.seam_welds, "{name} in {n}: one copy per weld left over");
            assert!(corner_bits(&out) == expected, "{name} in {n} parts: different triangles, normals or colours");
            let t = topology(&out, 0.0);
            assert_eq!(t.bad_edges, open, "{name} in {n}: {t:?}");
            assert_eq!(t.unused_vertices, stats.seam_welds, "{name} in {n}");
            // Each part's triangles use its own vertices or, on the seam, the part below's.
            for q in 0..n {
                let r = out.part(q);
                let lowest = if q > 0 { out.part(q - 1).first_vertex } else { 0 };
                let ids = &out.indices()[3 * r.first_triangle..3 * (r.first_triangle + r.triangles)];
                assert!(ids.iter().all(|&v| (lowest..r.first_vertex + r.vertices).contains(&(v as usize))), "{name} in {n}: part {q}");
            }
        }
    }
}

fn arb_ball() -> impl Strategy<Value = (Vec3, f32, f32, u8)> {
    ((-0.5f32..0.5, -0.5f32..0.5, -0.5f32..0.5), 0.5f32..1.5, 0.15f32..0.45, 0u8..3).prop_map(|((x, y, z), s, r, g)| (Vec3::new(x, y, z), s, r, g))
}

proptest! {
    // A failing case is saved beside this file (tests/<name>.proptest-regressions: commit it)
    // and replayed first; the default place needs a lib.rs, which tests/ has not.
    #![proptest_config(ProptestConfig { cases: std::env::var("SKEG_MESH_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(24), failure_persistence: Some(Box::new(prop::test_runner::FileFailurePersistence::WithSource("proptest-regressions"))), ..ProptestConfig::default() })]

    /// Any mix of balls, capsules, subtractive sources and groups gives a closed, consistently
    /// wound manifold (every edge shared by exactly two triangles, in opposite directions) with
    /// no degenerate triangle, and each component's Euler characteristic is even and ≤ 2.
    #[test]
    fn random_bodies_are_watertight(balls in prop::collection::vec(arb_ball(), 1..8), caps in prop::collection::vec((arb_ball(), (-0.4f32..0.4, -0.4f32..0.4, -0.4f32..0.4)), 0..3), neg in prop::collection::vec(arb_ball(), 0..2), blend in any::<bool>(), h in 0.015f32..0.05, iso in 0.2f32..0.7) {
        let mut f = Field::with_groups(&["a", "b", "c"]).unwrap();
        if blend { f.set_blend(0, 1).unwrap(); }
        for (c, s, r, g) in balls { f.add(Source::ball(c, s, r).in_group(g)).unwrap(); }
        for ((c, s, r, g), (dx, dy, dz)) in caps { f.add(Source::capsule(c, c + Vec3::new(dx, dy, dz), s, r).in_group(g)).unwrap(); }
        for (c, s, r, g) in neg { f.add(Source::ball(c, -0.5 * s, r).in_group(g)).unwrap(); }
        let m = polygonize(&f, MeshSettings::new(iso, Resolution::CellSize(h)));
        let t = topology(&m, 1e-10 * h * h);
        prop_assert_eq!(t.bad_edges, 0);
        prop_assert_eq!(t.degenerate, 0);
        prop_assert_eq!(t.unused_vertices, 0);
        for e in t.euler() { prop_assert!(e <= 2 && e % 2 == 0, "euler {:?}", t.euler()); }
    }

    /// Positive blended balls centred on one line make a smooth field decreasing away from the
    /// line: every component is a topological sphere (Euler characteristic 2). (Across the
    /// crease of two max-combined groups, marching cubes' face ambiguity can open a handle,
    /// so that case is covered by the watertightness property only.)
    #[test]
    fn blended_balls_on_a_line_give_spheres(dir in (-1f32..1.0, -1f32..1.0, 0.2f32..1.0), balls in prop::collection::vec((-0.6f32..0.6, 0.5f32..1.5, 0.15f32..0.4), 1..6), h in 0.015f32..0.04) {
        let d = Vec3::new(dir.0, dir.1, dir.2).normalize();
        let mut f = Field::new();
        for (t, s, r) in balls { f.add(Source::ball(d * t, s, r)).unwrap(); }
        let m = polygonize(&f, MeshSettings::new(0.5, Resolution::CellSize(h)));
        let t = topology(&m, 1e-10 * h * h);
        prop_assert_eq!(t.bad_edges, 0);
        prop_assert_eq!(t.degenerate, 0);
        for e in t.euler() { prop_assert_eq!(e, 2, "euler {:?}", t.euler()); }
    }
}

#[test]
fn vertex_normals_equal_the_reference_gradient_for_every_kernel() {
    // Bricks of same-kernel balls take the 4-sources-per-lane gradient; it must agree with
    // Field::sample (the scalar reference) at every vertex.
    for kernel in [Kernel::Polynomial, Kernel::InverseSquare, Kernel::Three] {
        let mut f = Field::new();
        for i in 0..7 {
            let c = Vec3::new(0.5 + 0.12 * (i as f32 * 1.7).sin(), 0.5 + 0.1 * (i as f32 * 2.3).cos(), 0.5 + 0.03 * i as f32);
            let s = if i == 6 { -0.3 } else { 0.5 };
            f.add(match kernel {
                Kernel::Three => Source::three_ball(c, s, 12.0),
                Kernel::InverseSquare => Source { kernel, ..Source::ball(c, 0.02 * s, 0.35) },
                Kernel::Polynomial => Source::ball(c, s * 2.0, 0.3),
            })
            .unwrap();
        }
        let iso = match kernel { Kernel::Three => 80.0, Kernel::InverseSquare => 0.5, Kernel::Polynomial => 0.5 };
        let m = polygonize(&f, MeshSettings::new(iso, Resolution::CellSize(0.01)));
        assert!(m.vertex_count() > 500, "{kernel:?}");
        let mut worst = 0.0f32;
        for i in 0..m.vertex_count() {
            let reference = -f.sample(p(&m, i as u32)).gradient.normalize();
            worst = worst.max(Vec3::from(m.normal(i)).angle_between(reference).to_degrees());
        }
        assert!(worst < 0.05, "{kernel:?}: {worst}°");
    }
}
