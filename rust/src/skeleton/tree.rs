//! Checks that bones form one tree over the joints: reports the first cycle (its joints in
//! loop order) or a joint not connected to the root.

use super::error::SkeletonError;
use std::collections::{HashSet, VecDeque};

fn find(uf: &mut [u32], mut i: u32) -> u32 {
    while uf[i as usize] != i {
        uf[i as usize] = uf[uf[i as usize] as usize];
        i = uf[i as usize];
    }
    i
}

/// Checks the bones form one tree: reports the first cycle (its joints in order) or a joint
/// not connected to the root.
pub fn check_tree(names: &[String], bones: &[[u32; 2]], root: u32) -> Result<(), SkeletonError> {
    let n = names.len();
    let mut uf: Vec<u32> = (0..n as u32).collect();
    for (i, &[a, c]) in bones.iter().enumerate() {
        let (ra, rc) = (find(&mut uf, a), find(&mut uf, c));
        if ra == rc {
            let path = forest_path(n, &bones[..i], a, c);
            return Err(SkeletonError::Cycle { joints: path.iter().chain([&a]).map(|&j| names[j as usize].clone()).collect() });
        }
        uf[ra as usize] = rc;
    }
    let root_set = find(&mut uf, root);
    let mut roots = HashSet::new();
    let mut stray = None;
    for j in 0..n as u32 {
        let r = find(&mut uf, j);
        roots.insert(r);
        if r != root_set && stray.is_none() {
            stray = Some(j);
        }
    }
    match stray {
        None => Ok(()),
        Some(j) => Err(SkeletonError::Disconnected {
            joint: names[j as usize].clone(),
            root: names[root as usize].clone(),
            parts: roots.len(),
        }),
    }
}

/// The joints on the path from `a` to `c` in the forest of `bones` (both ends included).
fn forest_path(n: usize, bones: &[[u32; 2]], a: u32, c: u32) -> Vec<u32> {
    let mut nbrs = vec![Vec::new(); n];
    for &[x, y] in bones {
        nbrs[x as usize].push(y);
        nbrs[y as usize].push(x);
    }
    let mut from = vec![u32::MAX; n];
    from[a as usize] = a;
    let mut queue = VecDeque::from([a]);
    while let Some(j) = queue.pop_front() {
        if j == c {
            break;
        }
        for &k in &nbrs[j as usize] {
            if from[k as usize] == u32::MAX {
                from[k as usize] = j;
                queue.push_back(k);
            }
        }
    }
    let mut path = vec![c];
    let mut j = c;
    while j != a {
        j = from[j as usize];
        path.push(j);
    }
    path.reverse();
    path
}

