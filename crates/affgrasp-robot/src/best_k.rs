//! A fixed-capacity keeper of the `K` lowest-scoring items, on the stack, for the IK hot paths.

/// The `K` items with the lowest scores pushed so far, in ascending score order. Ties keep the
/// earlier item first, so the result depends only on the push order.
#[derive(Debug, Clone)]
pub(crate) struct BestK<T: Copy, const K: usize> {
    items: [Option<(f64, T)>; K],
}

impl<T: Copy, const K: usize> BestK<T, K> {
    pub fn new() -> Self {
        BestK { items: [None; K] }
    }

    /// Offers `item` with `score`; a NaN score is never kept.
    pub fn push(&mut self, score: f64, item: T) {
        if score.is_nan() {
            return;
        }
        let Some(position) = self.items.iter().position(|slot| slot.is_none_or(|(s, _)| score < s)) else {
            return;
        };
        self.items[position..].rotate_right(1);
        self.items[position] = Some((score, item));
    }

    /// The kept `(score, item)` pairs, best first.
    pub fn iter(&self) -> impl Iterator<Item = &(f64, T)> {
        self.items.iter().map_while(Option::as_ref)
    }

    /// The lowest-scoring item.
    pub fn first(&self) -> Option<&(f64, T)> {
        self.items[0].as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::BestK;

    #[test]
    fn keeps_the_lowest_scores_in_order_and_drops_nan() {
        let mut best = BestK::<u32, 3>::new();
        assert!(best.first().is_none());
        for (score, item) in [(5.0, 0), (1.0, 1), (f64::NAN, 2), (3.0, 3), (1.0, 4), (9.0, 5)] {
            best.push(score, item);
        }
        let kept: Vec<(f64, u32)> = best.iter().copied().collect();
        assert_eq!(kept, vec![(1.0, 1), (1.0, 4), (3.0, 3)]);
    }
}
