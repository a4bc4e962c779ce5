//! The 256-case marching-cubes table, generated once at start-up from the cube's face
//! contours instead of typed in.
//!
//! Corner c of a cell sits at offset (c & 1, c >> 1 & 1, c >> 2 & 1). On each face the
//! contour joins crossed edges; on an ambiguous face (diagonal corners inside) the inside
//! corners are always cut off separately. The rule depends only on the face's 4 corners, so
//! two cells sharing a face build the same contour there: the surface is closed. The
//! contours of a cell chain into loops (each crossed edge ends one face segment and starts
//! another), and each loop is fanned into triangles wound counter-clockwise seen from
//! outside (three.js front faces), i.e. `(b − a) × (c − a)` points out of the inside.

use std::sync::OnceLock;

/// The 12 edges of a cell as (lower corner, upper corner); edge e runs along axis e / 4.
pub const EDGES: [(u8, u8); 12] = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)];

/// Most triangles one case yields (checked when the table is built).
pub const MAX_TRIANGLES: usize = 6;

/// Per case (bit c set: corner c is inside): crossed edges and triangles.
pub struct CaseTable {
    /// Bit e set: edge e is crossed by the surface.
    pub edge_mask: [u16; 256],
    /// Number of triangles.
    pub tri_count: [u8; 256],
    /// Triangles as edge indices, 3 per triangle.
    pub tris: [[u8; 3 * MAX_TRIANGLES]; 256],
}

/// The table (built on first use, about 50 µs).
pub fn case_table() -> &'static CaseTable {
    static TABLE: OnceLock<CaseTable> = OnceLock::new();
    TABLE.get_or_init(build)
}

fn corner(x: u8, y: u8, z: u8) -> u8 {
    x | y << 1 | z << 2
}

fn edge_between(a: u8, b: u8) -> usize {
    EDGES.iter().position(|&(p, q)| (p, q) == (a, b) || (p, q) == (b, a)).expect("corners share an edge")
}

/// The 6 faces, each as its 4 corners counter-clockwise seen from outside the cell.
fn faces() -> [[u8; 4]; 6] {
    let mut out = [[0u8; 4]; 6];
    for axis in 0..3 {
        for side in 0..2u8 {
            // (u, v) = the two other axes in cyclic order, so e_u × e_v = +e_axis.
            let square = [(0u8, 0u8), (1, 0), (1, 1), (0, 1)];
            let mut f = square.map(|(u, v)| {
                let mut c = [0u8; 3];
                c[axis] = side;
                c[(axis + 1) % 3] = u;
                c[(axis + 2) % 3] = v;
                corner(c[0], c[1], c[2])
            });
            if side == 0 {
                f.reverse(); // the outward normal is −e_axis
            }
            out[axis * 2 + side as usize] = f;
        }
    }
    out
}

/// The two faces (bit axis·2 + side) that contain edge e.
fn edge_faces(e: u8) -> u8 {
    let (lower, _) = EDGES[e as usize];
    let axis = e as usize / 4;
    (0..3).filter(|&b| b != axis).fold(0, |m, b| m | 1 << (b * 2 + (lower as usize >> b & 1)))
}

fn build() -> CaseTable {
    let faces = faces();
    let mut t = CaseTable { edge_mask: [0; 256], tri_count: [0; 256], tris: [[0; 3 * MAX_TRIANGLES]; 256] };
    for case in 0..256usize {
        let inside = |c: u8| case >> c & 1 == 1;
        let mut next = [u8::MAX; 12];
        for f in &faces {
            let crossings: Vec<(usize, bool)> = (0..4)
                .filter_map(|i| {
                    let (a, b) = (f[i], f[(i + 1) % 4]);
                    (inside(a) != inside(b)).then(|| (edge_between(a, b), !inside(a)))
                })
                .collect();
            // Going round the face, crossings alternate enter (outside → inside) and exit; a
            // segment runs from each enter to the next exit, which cuts each inside corner
            // (or run of inside corners) off on its own.
            for (k, &(e, enter)) in crossings.iter().enumerate() {
                if enter {
                    let (x, is_enter) = crossings[(k + 1) % crossings.len()];
                    debug_assert!(!is_enter);
                    next[e] = x as u8;
                }
            }
        }
        let mut mask = 0u16;
        for (e, &(a, b)) in EDGES.iter().enumerate() {
            if inside(a) != inside(b) {
                mask |= 1 << e;
                assert!(next[e] != u8::MAX, "case {case}: edge {e} has no successor");
            }
        }
        t.edge_mask[case] = mask;
        let mut seen = 0u16;
        let mut n = 0usize;
        for start in 0..12 {
            if mask >> start & 1 == 0 || seen >> start & 1 == 1 {
                continue;
            }
            let mut ring = Vec::new();
            let mut e = start;
            while seen >> e & 1 == 0 {
                seen |= 1 << e;
                ring.push(e as u8);
                e = next[e] as usize;
            }
            assert_eq!(e, start, "case {case}: contour does not close");
            // Fan from an apex such that no triangle lies within a face of the cell: the
            // neighbour across an ambiguous face would make the same triangle back to back.
            let k = ring.len();
            let apex = (0..k)
                .find(|&a| (1..k - 1).all(|i| edge_faces(ring[a]) & edge_faces(ring[(a + i) % k]) & edge_faces(ring[(a + i + 1) % k]) == 0))
                .unwrap_or_else(|| panic!("case {case}: no fan apex keeps triangles off the faces"));
            ring.rotate_left(apex);
            for i in 1..ring.len() - 1 {
                // The loop runs counter-clockwise seen from outside (checked by a test).
                let tri = [ring[0], ring[i], ring[i + 1]];
                assert!(n < MAX_TRIANGLES, "case {case} needs more than {MAX_TRIANGLES} triangles");
                t.tris[case][3 * n..3 * n + 3].copy_from_slice(&tri);
                n += 1;
            }
        }
        t.tri_count[case] = n as u8;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn midpoint(e: u8) -> Vec3 {
        let (a, b) = EDGES[e as usize];
        let p = |c: u8| Vec3::new((c & 1) as f32, (c >> 1 & 1) as f32, (c >> 2 & 1) as f32);
        (p(a) + p(b)) * 0.5
    }

    #[test]
    fn empty_and_full_cells_have_no_triangles() {
        let t = case_table();
        assert_eq!((t.tri_count[0], t.tri_count[255], t.edge_mask[0], t.edge_mask[255]), (0, 0, 0, 0));
        assert!((1..255).all(|c| t.tri_count[c] > 0));
    }

    #[test]
    fn single_corner_triangle_faces_away_from_the_inside_corner() {
        let t = case_table();
        for c in 0..8u8 {
            let case = 1usize << c;
            assert_eq!(t.tri_count[case], 1);
            let tri = &t.tris[case][..3];
            let (a, b, d) = (midpoint(tri[0]), midpoint(tri[1]), midpoint(tri[2]));
            let n = (b - a).cross(d - a);
            let corner = Vec3::new((c & 1) as f32, (c >> 1 & 1) as f32, (c >> 2 & 1) as f32);
            assert!(n.dot((a + b + d) / 3.0 - corner) > 0.0, "corner {c}");
        }
    }

    #[test]
    fn complement_cases_have_opposite_winding() {
        // Every directed edge of case c's triangles appears reversed in case 255 − c when the
        // two cases have the same contours (no ambiguous face): check the 1-corner family.
        let t = case_table();
        for c in 0..8 {
            let (a, b) = (1usize << c, 255 - (1usize << c));
            let ta = &t.tris[a][..3];
            let tb = &t.tris[b][..3];
            let rot = |x: &[u8]| [[x[0], x[1], x[2]], [x[1], x[2], x[0]], [x[2], x[0], x[1]]];
            assert!(rot(tb).contains(&[ta[0], ta[2], ta[1]]), "corner {c}: {ta:?} vs {tb:?}");
        }
    }

    #[test]
    fn no_triangle_lies_within_a_cell_face() {
        let t = case_table();
        for case in 0..256 {
            for tri in t.tris[case][..3 * t.tri_count[case] as usize].chunks(3) {
                assert_eq!(edge_faces(tri[0]) & edge_faces(tri[1]) & edge_faces(tri[2]), 0, "case {case}: {tri:?}");
            }
        }
    }

    #[test]
    fn every_crossed_edge_is_used_by_a_triangle() {
        let t = case_table();
        for case in 0..256 {
            let used = t.tris[case][..3 * t.tri_count[case] as usize].iter().fold(0u16, |m, &e| m | 1 << e);
            assert_eq!(used, t.edge_mask[case], "case {case}");
        }
    }
}
