//! The traversal of a skeleton from its current root: joints with parents before children
//! (depth-first, so every subtree is a contiguous run), each joint's parent, the bone to it,
//! its depth and its subtree's size. Recomputed in place when the root changes (ozz's
//! parent-first arrays, with a root that can move).

/// Marks "no joint / no bone" (the root's parent and parent bone).
pub const NONE: u32 = u32::MAX;

/// A skeleton's joints in traversal order from one root, with buffers sized once.
#[derive(Debug, Clone)]
pub struct Order {
    /// Joints, parents before children.
    pub order: Vec<u32>,
    /// Position of each joint in `order`.
    pub position: Vec<u32>,
    /// Parent of each joint ([`NONE`] for the root).
    pub parent: Vec<u32>,
    /// The bone joining each joint to its parent ([`NONE`] for the root).
    pub parent_bone: Vec<u32>,
    /// Bones between each joint and the root.
    pub depth: Vec<u32>,
    /// Joints in each joint's subtree, itself included.
    pub subtree_len: Vec<u32>,
    stack: Vec<u32>,
}

impl Order {
    /// Buffers for `n` joints (filled by [`Order::compute`]).
    pub fn new(n: usize) -> Self {
        Order {
            order: Vec::with_capacity(n),
            position: vec![0; n],
            parent: vec![NONE; n],
            parent_bone: vec![NONE; n],
            depth: vec![0; n],
            subtree_len: vec![0; n],
            stack: Vec::with_capacity(n),
        }
    }

    /// Traverses the tree from `root`. `adj[adj_start[j]..adj_start[j + 1]]` lists joint j's
    /// neighbours as `[joint, bone]`, in document order. Allocates nothing.
    pub fn compute(&mut self, adj_start: &[u32], adj: &[[u32; 2]], root: u32) {
        self.order.clear();
        self.stack.clear();
        self.parent[root as usize] = NONE;
        self.parent_bone[root as usize] = NONE;
        self.depth[root as usize] = 0;
        self.stack.push(root);
        while let Some(j) = self.stack.pop() {
            self.position[j as usize] = self.order.len() as u32;
            self.order.push(j);
            let (s, e) = (adj_start[j as usize] as usize, adj_start[j as usize + 1] as usize);
            // Reversed so that children come out in document order.
            for k in (s..e).rev() {
                let [c, b] = adj[k];
                if b != self.parent_bone[j as usize] {
                    self.parent[c as usize] = j;
                    self.parent_bone[c as usize] = b;
                    self.depth[c as usize] = self.depth[j as usize] + 1;
                    self.stack.push(c);
                }
            }
        }
        for &j in &self.order {
            self.subtree_len[j as usize] = 1;
        }
        for &j in self.order.iter().rev() {
            let p = self.parent[j as usize];
            if p != NONE {
                self.subtree_len[p as usize] += self.subtree_len[j as usize];
            }
        }
    }
}
