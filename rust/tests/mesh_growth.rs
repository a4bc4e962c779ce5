//! Growing mesh buffers: a small body keeps small buffers, a big one doubles them until its
//! mesh fits, and the mesh is bit for bit the one fixed buffers of the limit's size give.

use glam::Vec3;
use skeg::field::{Field, Source};
use skeg::mesh::{MeshBuffers, MeshSettings, Mesher, Resolution, INITIAL_VERTICES};

fn balls(n: usize, radius: f32) -> Field {
    let mut f = Field::new();
    for i in 0..n {
        let a = i as f32 * 0.9;
        f.add(Source::ball(Vec3::new(a.sin() * 0.5, (a * 1.7).cos() * 0.4, 0.08 * i as f32 - 0.4), 1.0, radius)).unwrap();
    }
    f
}

/// Every triangle's corners as position and normal bits, in mesh order.
fn bits(m: &MeshBuffers) -> Vec<[u32; 18]> {
    m.triangles()
        .map(|t| {
            let mut out = [0; 18];
            for (k, &v) in t.iter().enumerate() {
                let (p, n) = (m.position(v as usize), m.normal(v as usize));
                for a in 0..3 {
                    out[6 * k + a] = p[a].to_bits();
                    out[6 * k + 3 + a] = n[a].to_bits();
                }
            }
            out
        })
        .collect()
}

#[test]
fn a_small_body_keeps_the_initial_buffers() {
    let f = balls(1, 0.3);
    let mut out = MeshBuffers::growing(1 << 17, 1 << 18).unwrap();
    let before = out.bytes();
    let s = Mesher::new().polygonize(&f, &MeshSettings::new(0.5, Resolution::Cells(24)), &mut out).unwrap();
    assert!(!s.overflow && s.triangles > 500);
    assert_eq!((out.max_vertices(), out.max_triangles()), (INITIAL_VERTICES, 2 * INITIAL_VERTICES));
    assert_eq!(out.bytes(), before);
    assert_eq!(before, 36 * INITIAL_VERTICES + 12 * 2 * INITIAL_VERTICES);
}

#[test]
fn a_big_body_grows_by_doubling_to_the_mesh_of_fixed_buffers() {
    let f = balls(16, 0.35);
    let settings = MeshSettings::new(0.5, Resolution::CellSize(0.01));
    let mut fixed = MeshBuffers::new(1 << 20, 1 << 21).unwrap();
    let want = Mesher::new().polygonize(&f, &settings, &mut fixed).unwrap();
    assert!(!want.overflow && want.vertices > 8 * INITIAL_VERTICES, "{} vertices", want.vertices);

    let mut out = MeshBuffers::growing(1 << 20, 1 << 21).unwrap();
    let got = Mesher::new().polygonize(&f, &settings, &mut out).unwrap();
    assert!(!got.overflow);
    assert_eq!((got.vertices, got.triangles), (want.vertices, want.triangles));
    assert_eq!(bits(&out), bits(&fixed));
    // Powers of two above the mesh, at most twice it.
    let cap = out.max_vertices();
    assert!(cap.is_power_of_two() && cap >= got.vertices && cap < 2 * got.vertices.max(INITIAL_VERTICES));
    assert!(out.bytes() < fixed.bytes() / 4);

    // Steady: the same frame again neither grows nor moves the buffers.
    let ptr = out.positions().as_ptr();
    Mesher::new().polygonize(&f, &settings, &mut out).unwrap();
    assert_eq!((out.max_vertices(), out.positions().as_ptr()), (cap, ptr));
}

#[test]
fn growth_stops_at_the_limit_with_the_overflow_reported() {
    let f = balls(16, 0.35);
    let settings = MeshSettings::new(0.5, Resolution::CellSize(0.01));
    let mut out = MeshBuffers::growing(3 * INITIAL_VERTICES, 6 * INITIAL_VERTICES).unwrap();
    let s = Mesher::new().polygonize(&f, &settings, &mut out).unwrap();
    assert!(s.overflow && out.overflow());
    assert_eq!((out.max_vertices(), out.max_triangles()), (3 * INITIAL_VERTICES, 6 * INITIAL_VERTICES));
    assert!(out.triangles().all(|t| t.iter().all(|&v| (v as usize) < s.vertices)), "indices stay in range");
    assert!(!out.grow(), "at the limit");
}

#[test]
fn a_frame_in_parts_that_overflows_grows_for_the_next() {
    let f = balls(16, 0.35);
    let settings = MeshSettings::new(0.5, Resolution::CellSize(0.01));
    let mut mesher = Mesher::new();
    let mut out = MeshBuffers::growing(1 << 20, 1 << 21).unwrap();
    let mut frame = |out: &mut MeshBuffers| {
        mesher.begin(&f, &settings, out, 3).unwrap();
        for job in mesher.jobs(&f, out) {
            job.run();
        }
        let s = mesher.finish(out);
        let grew = out.grow();
        (s, grew)
    };
    let mut frames = 0;
    loop {
        frames += 1;
        let (s, grew) = frame(&mut out);
        if !s.overflow {
            assert!(!grew);
            break;
        }
        assert!(grew && frames < 12);
    }
    assert!(frames > 1);
}
