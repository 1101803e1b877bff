//! Counting: binary counts with precision/recall/F1/ROC rates, and confusion matrices.

use serde::{Deserialize, Serialize};

/// True/false positives/negatives of one binary decision.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct BinaryCounts {
    /// True positives: predicted positive, actually positive.
    pub tp: u64,
    /// False positives: predicted positive, actually negative.
    pub fp: u64,
    /// True negatives: predicted negative, actually negative.
    pub tn: u64,
    /// False negatives: predicted negative, actually positive (`fn` is a keyword; the JSON key
    /// is `fn_` too).
    pub fn_: u64,
}

impl BinaryCounts {
    /// Counts one decision.
    pub fn add(&mut self, predicted: bool, actual: bool) {
        match (predicted, actual) {
            (true, true) => self.tp += 1,
            (true, false) => self.fp += 1,
            (false, false) => self.tn += 1,
            (false, true) => self.fn_ += 1,
        }
    }

    /// Sum of two counts.
    pub fn merged(self, o: Self) -> Self {
        Self { tp: self.tp + o.tp, fp: self.fp + o.fp, tn: self.tn + o.tn, fn_: self.fn_ + o.fn_ }
    }

    /// TP / (TP + FP), 0 when nothing was predicted.
    pub fn precision(&self) -> f64 {
        ratio(self.tp, self.tp + self.fp)
    }

    /// TP / (TP + FN) (sensitivity, true positive rate), 0 when nothing was positive.
    pub fn recall(&self) -> f64 {
        ratio(self.tp, self.tp + self.fn_)
    }

    /// Harmonic mean of precision and recall.
    pub fn f1(&self) -> f64 {
        ratio(2 * self.tp, 2 * self.tp + self.fp + self.fn_)
    }

    /// FP / (FP + TN).
    pub fn false_positive_rate(&self) -> f64 {
        ratio(self.fp, self.fp + self.tn)
    }

    /// Youden's J = sensitivity + specificity − 1 = TPR − FPR.
    pub fn youden_j(&self) -> f64 {
        self.recall() - self.false_positive_rate()
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

/// A square confusion matrix, `counts[actual][predicted]`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Confusion {
    /// The name of each row and column, in index order.
    pub labels: Vec<String>,
    /// `labels.len()` rows of `labels.len()` counts: `counts[a][p]` samples of true label `a`
    /// were predicted as `p`.
    pub counts: Vec<Vec<u64>>,
}

/// Per-label and averaged precision, recall and F1 plus accuracy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassScores {
    /// Share of samples on the diagonal (0 for an empty matrix).
    pub accuracy: f64,
    /// Precision averaged over labels weighted by each label's support (so weighted recall
    /// equals accuracy, as in the paper's Figs. 17–18).
    pub precision: f64,
    /// Recall averaged with the same weights: [`Self::accuracy`] up to rounding.
    pub recall: f64,
    /// Per-label F1 averaged with the same weights (not the F1 of the averaged precision and
    /// recall).
    pub f1: f64,
    /// Unweighted mean over the labels that occur (support > 0) of their precision.
    pub macro_precision: f64,
    /// Unweighted mean of their recall.
    pub macro_recall: f64,
    /// Unweighted mean of their F1.
    pub macro_f1: f64,
    /// Samples counted (the matrix's total).
    pub samples: u64,
}

impl Confusion {
    /// An empty matrix over `labels`.
    pub fn new(labels: Vec<String>) -> Self {
        let n = labels.len();
        Self { labels, counts: vec![vec![0; n]; n] }
    }

    /// Counts one sample.
    pub fn add(&mut self, actual: usize, predicted: usize) {
        self.counts[actual][predicted] += 1;
    }

    /// The element-wise sum of two matrices over the same labels.
    pub fn merged(mut self, other: &Self) -> Self {
        debug_assert_eq!(self.labels, other.labels, "merging confusion matrices over different labels");
        for (row, other_row) in self.counts.iter_mut().zip(&other.counts) {
            for (c, o) in row.iter_mut().zip(other_row) {
                *c += o;
            }
        }
        self
    }

    /// Accuracy and the averaged scores.
    pub fn scores(&self) -> ClassScores {
        let n = self.labels.len();
        let total: u64 = self.counts.iter().flatten().sum();
        let correct: u64 = (0..n).map(|i| self.counts[i][i]).sum();
        let (mut wp, mut wr, mut wf) = (0.0, 0.0, 0.0);
        let (mut mp, mut mr, mut mf, mut present) = (0.0, 0.0, 0.0, 0usize);
        for i in 0..n {
            let support: u64 = self.counts[i].iter().sum();
            if support == 0 {
                continue;
            }
            let predicted: u64 = (0..n).map(|a| self.counts[a][i]).sum();
            let c = BinaryCounts { tp: self.counts[i][i], fp: predicted - self.counts[i][i], fn_: support - self.counts[i][i], tn: 0 };
            let w = support as f64 / total as f64;
            wp += w * c.precision();
            wr += w * c.recall();
            wf += w * c.f1();
            mp += c.precision();
            mr += c.recall();
            mf += c.f1();
            present += 1;
        }
        let m = present.max(1) as f64;
        ClassScores {
            accuracy: ratio(correct, total),
            precision: wp,
            recall: wr,
            f1: wf,
            macro_precision: mp / m,
            macro_recall: mr / m,
            macro_f1: mf / m,
            samples: total,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_scores() {
        let c = BinaryCounts { tp: 6, fp: 2, tn: 10, fn_: 4 };
        assert!((c.precision() - 0.75).abs() < 1e-12);
        assert!((c.recall() - 0.6).abs() < 1e-12);
        assert!((c.f1() - 2.0 * 0.75 * 0.6 / 1.35).abs() < 1e-12);
        assert!((c.youden_j() - (0.6 - 2.0 / 12.0)).abs() < 1e-12);
        assert_eq!(BinaryCounts::default().f1(), 0.0);
    }

    #[test]
    fn weighted_recall_is_accuracy() {
        let mut m = Confusion::new(vec!["a".into(), "b".into(), "c".into()]);
        for (a, p) in [(0, 0), (0, 0), (0, 1), (1, 1), (2, 0), (2, 2), (2, 2)] {
            m.add(a, p);
        }
        let s = m.scores();
        assert!((s.accuracy - 5.0 / 7.0).abs() < 1e-12);
        assert!((s.recall - s.accuracy).abs() < 1e-12);
        assert_eq!(s.samples, 7);
    }
}
