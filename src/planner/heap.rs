//! The open-list entry of the Dijkstra and A* searches: a node and its key, smallest key first
//! in a [`std::collections::BinaryHeap`], ties by node (so every search is deterministic).

use std::cmp::Ordering;

/// `node` with its key (a distance, or A*'s `f`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// The key: the smallest comes out of the heap first.
    pub key: f64,
    /// The node.
    pub node: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: BinaryHeap is a max-heap.
        other
            .key
            .total_cmp(&self.key)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BinaryHeap;

    #[test]
    fn smallest_key_first_ties_by_node() {
        let mut h: BinaryHeap<Entry> = [(3.0, 1), (1.0, 7), (1.0, 2), (2.0, 0)]
            .into_iter()
            .map(|(key, node)| Entry { key, node })
            .collect();
        let order: Vec<u32> = std::iter::from_fn(|| h.pop().map(|e| e.node)).collect();
        assert_eq!(order, [2, 7, 0, 1]);
    }
}
