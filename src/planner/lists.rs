//! Lists of lists in two flat arrays: the relaxed propagation walks each
//! reached fact's operators and each fired operator's adds once per
//! evaluated state, and with one allocation per list those walks chase a
//! pointer into a different part of the heap for every list; here the
//! lists sit one after another.

/// Lists `0..len()` of `u32`s, stored back to back.
#[derive(Clone, Debug, Default)]
pub(super) struct Lists {
    /// List `i` is `items[starts[i]..starts[i + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Lists {
    /// The lists of `lists`, in order.
    pub(super) fn new<'a>(lists: impl IntoIterator<Item = &'a [u32]>) -> Lists {
        let mut out = Lists {
            starts: vec![0],
            items: Vec::new(),
        };
        for l in lists {
            out.items.extend_from_slice(l);
            out.starts.push(out.items.len() as u32);
        }
        out
    }

    /// `n` lists, list `k` holding every `i` (in increasing order) for
    /// which `members(i)` names `k`: the inverse of `members` over
    /// `0..count` (e.g. each fact's operators from each operator's
    /// conditions).
    pub(super) fn inverse<'a>(
        n: usize,
        count: usize,
        members: impl Fn(usize) -> &'a [u32],
    ) -> Lists {
        let mut len = vec![0u32; n + 1];
        for i in 0..count {
            for &k in members(i) {
                len[k as usize + 1] += 1;
            }
        }
        for k in 0..n {
            len[k + 1] += len[k];
        }
        let starts = len.clone();
        let mut next = len;
        let mut items = vec![0u32; starts[n] as usize];
        for i in 0..count {
            for &k in members(i) {
                items[next[k as usize] as usize] = i as u32;
                next[k as usize] += 1;
            }
        }
        Lists { starts, items }
    }

    /// List `i`.
    #[inline]
    pub(super) fn get(&self, i: usize) -> &[u32] {
        &self.items[self.starts[i] as usize..self.starts[i + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_their_inverse() {
        let lists: Vec<Vec<u32>> = vec![vec![2, 0], vec![], vec![0, 1]];
        let flat = Lists::new(lists.iter().map(Vec::as_slice));
        assert_eq!(flat.get(0), &[2, 0]);
        assert!(flat.get(1).is_empty());
        assert_eq!(flat.get(2), &[0, 1]);
        let inv = Lists::inverse(3, lists.len(), |i| &lists[i]);
        assert_eq!(inv.get(0), &[0, 2]);
        assert_eq!(inv.get(1), &[2]);
        assert_eq!(inv.get(2), &[0]);
    }
}
