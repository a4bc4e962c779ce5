//! Native timing of the penguin body (public/characters/penguin.json) in its rest pose
//! (`cargo run --release --example penguin`); the WASM figures are in bench/metaballs.bench.ts.
use skeg::field::BodyDoc;
use skeg::mesh::{MeshBuffers, MeshSettings, Mesher, Resolution};
use std::time::Instant;

fn main() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../public/characters/penguin.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let joints = v["skeleton"]["joints"].as_array().unwrap();
    let names: Vec<&str> = joints.iter().map(|j| j["name"].as_str().unwrap()).collect();
    let rest: Vec<f32> = joints.iter().flat_map(|j| j["position"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32)).collect();
    let index = |n: &serde_json::Value| names.iter().position(|m| *m == n.as_str().unwrap()).unwrap() as u32;
    let bones: Vec<u32> = v["skeleton"]["bones"].as_array().unwrap().iter().flat_map(|b| [index(&b[0]), index(&b[1])]).collect();
    let doc = BodyDoc::from_json(&v["body"].to_string()).unwrap();
    let (field, _binding) = doc.bind(&names, &bones, &rest).unwrap();
    let mut out = MeshBuffers::new(200_000, 400_000).unwrap();
    let mut mesher = Mesher::new();
    for res in [Resolution::Cells(64), Resolution::Cells(128), Resolution::CellSize(doc.cell_size.unwrap_or(0.02))] {
        let settings = MeshSettings::new(doc.iso, res);
        let mut times = Vec::new();
        let mut stats = Default::default();
        for _ in 0..100 {
            let t0 = Instant::now();
            stats = mesher.polygonize(&field, &settings, &mut out).unwrap();
            times.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        println!("{res:?}: min {:.3} median {:.3} ms, {stats:?}", times[0], times[50]);
    }
}
