//! Native timing of the mesher on three.js' moving-ball scene (`cargo run --release --example three_scene`),
//! for profiling without WASM; the comparison with three.js is bench/metaballs.bench.ts.
use glam::Vec3;
use skeg::field::{Field, Source};
use skeg::mesh::{MeshBuffers, MeshSettings, Mesher, Resolution};
use std::time::Instant;

fn ball(i: usize, t: f32) -> Vec3 {
    let i = i as f32;
    Vec3::new(
        (i + 1.26 * t * (1.03 + 0.5 * (0.21 * i).cos())).sin() * 0.27 + 0.5,
        (i + 1.12 * t * (1.22 + 0.1424 * i).cos()).cos().abs() * 0.77,
        (i + 1.32 * t * 0.1 * (0.92 + 0.53 * i).sin()).cos() * 0.27 + 0.5,
    )
}

fn main() {
    let mut out = MeshBuffers::new(400_000, 800_000).unwrap();
    let mut mesher = Mesher::new();
    let mut field = Field::new();
    // SKEG_ONLY=128/30 runs one configuration; SKEG_FRAMES sets the frame count (profiling);
    // SKEG_PARTS=n makes each frame in n slabs on n threads (std::thread::scope) and also
    // reports the planning step (Mesher::begin) alone.
    let parts: usize = std::env::var("SKEG_PARTS").ok().and_then(|p| p.parse().ok()).unwrap_or(0);
    // SKEG_SEQ=1: the slabs one after the other on this thread (their cost without threads).
    let sequential = std::env::var("SKEG_SEQ").is_ok_and(|v| v == "1");
    let only = std::env::var("SKEG_ONLY").ok();
    let frames: usize = std::env::var("SKEG_FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(200);
    for n in [10usize, 30] {
        for res in [28u32, 64, 128] {
            if only.as_ref().is_some_and(|o| *o != format!("{res}/{n}")) {
                continue;
            }
            let s = 1.2 / (((n as f32).sqrt() - 1.0) / 4.0 + 1.0);
            let lo = 1.0 / res as f32;
            let hi = (res - 2) as f32 / res as f32;
            let settings = MeshSettings { iso: 80.0, resolution: Resolution::Cells(res - 3), bounds: Some((Vec3::splat(lo), Vec3::splat(hi))) };
            let (mut times, mut begins, mut part_ms) = (Vec::new(), Vec::new(), Vec::<Vec<f64>>::new());
            let mut stats = Default::default();
            for f in 0..frames {
                field.clear();
                for i in 0..n {
                    field.add(Source::three_ball(ball(i, f as f32 / 120.0), s, 12.0)).unwrap();
                }
                let t0 = Instant::now();
                if parts == 0 {
                    stats = mesher.polygonize(&field, &settings, &mut out).unwrap();
                } else {
                    mesher.begin(&field, &settings, &mut out, parts).unwrap();
                    begins.push(t0.elapsed().as_secs_f64() * 1e3);
                    let spent: Vec<f64> = if sequential {
                        mesher
                            .jobs(&field, &mut out)
                            .map(|job| {
                                let t = Instant::now();
                                job.run();
                                t.elapsed().as_secs_f64() * 1e3
                            })
                            .collect()
                    } else {
                        std::thread::scope(|s| {
                        let running: Vec<_> = mesher
                            .jobs(&field, &mut out)
                            .map(|job| {
                                s.spawn(move || {
                                    let t = Instant::now();
                                    job.run();
                                    t.elapsed().as_secs_f64() * 1e3
                                })
                            })
                            .collect();
                        running.into_iter().map(|h| h.join().unwrap()).collect()
                    })
                    };
                    part_ms.push(spent);
                    stats = mesher.finish(&mut out);
                }
                times.push(t0.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(f64::total_cmp);
            begins.sort_by(f64::total_cmp);
            if parts > 0 {
                let per_part: Vec<String> = (0..parts)
                    .map(|p| {
                        let mut t: Vec<f64> = part_ms.iter().map(|v| v[p]).collect();
                        t.sort_by(f64::total_cmp);
                        format!("{:.3}", t[t.len() / 2])
                    })
                    .collect();
                println!("  {parts} threads (spawned per frame); planning alone: median {:.3} ms; slabs {} ms; {} seam welds", begins[frames / 2], per_part.join(" / "), stats.seam_welds);
            }
            println!("{res}³/{n}: min {:.3} median {:.3} ms, {} tris, bricks {} touched {} evaluated {}", times[0], times[frames / 2], stats.triangles, stats.bricks, stats.bricks_touched, stats.bricks_evaluated);
        }
    }
}
