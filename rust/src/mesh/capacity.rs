//! Capacity reservation for the mesher's reused scratch vectors.

/// Reserves room for `n` items in `v` with 50 % headroom (when it has less), so a body that
/// moves a little from frame to frame does not reallocate. Does not change `v`'s length.
pub(super) fn reserve_len<T>(v: &mut Vec<T>, n: usize) {
    if v.capacity() < n {
        v.reserve_exact(n + n / 2 - v.len());
    }
}
