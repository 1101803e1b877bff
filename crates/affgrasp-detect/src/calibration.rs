//! Temperature scaling of the CO-CNN's class probabilities, and what a reading leaves open:
//! the runner-up class and the two halves of the orientation circle.
//!
//! A network trained with cross-entropy is over-confident on objects unlike its training data (a
//! scanned spoon read as a pen at 0.38 while three classes share the rest). Temperature scaling
//! (Guo et al., ICML 2017, "On Calibration of Modern Neural Networks") divides the log-probabilities
//! by one T > 0 fitted on held-out objects: the most probable class stays the same, only how sure
//! the reading claims to be changes. `affgrasp eval` fits T on its calibration split and writes it
//! next to the weights.

use crate::{Classification, DetectError};
use affgrasp_core::{ObjectClass, OrientationBin};

/// The smallest probability taken into a logarithm: a softmax output can underflow to 0, and T
/// must stay fittable when the true class got none.
const MIN_PROBABILITY: f64 = 1e-12;

/// One temperature T for the class distribution: `p_i ∝ p_i^(1/T)`. T = 1 leaves it as it is;
/// T > 1 softens an over-confident network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassCalibration {
    temperature: f64,
}

impl ClassCalibration {
    /// No change (T = 1).
    pub const IDENTITY: ClassCalibration = ClassCalibration { temperature: 1.0 };

    /// A calibration with temperature `temperature`, finite and in [0.01, 100].
    pub fn new(temperature: f64) -> Result<Self, DetectError> {
        if temperature.is_finite() && (0.01..=100.0).contains(&temperature) {
            Ok(ClassCalibration { temperature })
        } else {
            Err(DetectError::Calibration(format!("the class temperature must be finite and in [0.01, 100], got {temperature}")))
        }
    }

    /// T.
    pub fn temperature(self) -> f64 {
        self.temperature
    }

    /// `probabilities` tempered and renormalised (same order; the largest stays the largest). T = 1
    /// returns them exactly as they are.
    pub fn apply(self, probabilities: &[f32]) -> Vec<f32> {
        if self == Self::IDENTITY {
            return probabilities.to_vec();
        }
        let logs: Vec<f64> = probabilities.iter().map(|&p| f64::from(p).max(MIN_PROBABILITY).ln() / self.temperature).collect();
        let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let weights: Vec<f64> = logs.iter().map(|l| (l - top).exp()).collect();
        let total: f64 = weights.iter().sum();
        weights.iter().map(|w| (w / total) as f32).collect()
    }

    /// `classification` with its class probabilities tempered (class and orientation unchanged).
    pub fn calibrate(self, classification: Classification) -> Classification {
        Classification { class_probabilities: self.apply(&classification.class_probabilities), ..classification }
    }
}

/// One candidate of a z-orientation reading: a bin and the probability of its half of the circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationCandidate {
    /// The most probable bin of the half.
    pub bin: OrientationBin,
    /// The orientation distribution's mass on the 18 bins of the half centred on the first
    /// candidate's bin (for the first) or on the opposite bin (for the second).
    pub probability: f32,
}

impl Classification {
    /// The second most probable class and its probability (the first of equals in
    /// [`ObjectClass::ALL`] order).
    pub fn runner_up(&self) -> (ObjectClass, f32) {
        let p = &self.class_probabilities;
        let best = self.class.index();
        let others = (0..p.len()).filter(|&i| i != best);
        // The first of equals: a later index replaces the one kept only when strictly larger.
        let second = others.reduce(|kept, i| if p[i] > p[kept] { i } else { kept }).expect("ten classes");
        (ObjectClass::ALL[second], self.class_probabilities[second])
    }

    /// The orientation read with its 180° ambiguity made explicit: the most probable bin with
    /// the mass of the half circle around it, and the most probable bin of the opposite half with
    /// that half's mass (the two probabilities sum to 1). A tool that looks alike end to end (a
    /// pen) splits its mass between the two; `None` for a rotationally symmetric class, whose
    /// orientation is undefined.
    pub fn orientation_candidates(&self) -> Option<[OrientationCandidate; 2]> {
        if self.class.is_rotationally_symmetric() {
            return None;
        }
        let p = &self.orientation_probabilities;
        let n = p.len();
        let first = self.orientation.index();
        // Bins within a quarter turn of `centre`: 9 on one side, 8 on the other (18 of 36).
        let half = |centre: usize| (0..n / 2).map(move |k| (centre + n - n / 4 + 1 + k) % n);
        let opposite = (first + n / 2) % n;
        let mass = |centre: usize| half(centre).map(|b| p[b]).sum::<f32>();
        let best_in = |centre: usize| half(centre).fold(centre, |best, b| if p[b] > p[best] { b } else { best });
        let bin = |b: usize| OrientationBin::new(b as u32).expect("a bin of the distribution");
        let (first_mass, second_mass) = (mass(first), mass(opposite));
        let total = (first_mass + second_mass).max(f32::MIN_POSITIVE);
        Some([
            OrientationCandidate { bin: bin(first), probability: first_mass / total },
            OrientationCandidate { bin: bin(best_in(opposite)), probability: second_mass / total },
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(class: ObjectClass, class_probabilities: Vec<f32>, orientation_probabilities: Vec<f32>) -> Classification {
        let best =
            (0..36u32).fold(0u32, |b, i| if orientation_probabilities[i as usize] > orientation_probabilities[b as usize] { i } else { b });
        Classification { class, orientation: OrientationBin::new(best).unwrap(), class_probabilities, orientation_probabilities }
    }

    fn pen(class_probabilities: Vec<f32>) -> Classification {
        let mut o = vec![0.0; 36];
        o[3] = 1.0;
        reading(ObjectClass::Pen, class_probabilities, o)
    }

    #[test]
    fn temperature_one_leaves_the_distribution_and_any_temperature_keeps_the_order() {
        let p = [0.6f32, 0.3, 0.1, 0.0];
        assert_eq!(ClassCalibration::IDENTITY.apply(&p), p);
        for t in [0.5, 2.0, 10.0] {
            let q = ClassCalibration::new(t).unwrap().apply(&p);
            assert!((q.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            assert!(q[0] > q[1] && q[1] > q[2] && q[2] >= q[3], "T {t}: {q:?}");
        }
        let soft = ClassCalibration::new(2.0).unwrap().apply(&p);
        assert!(soft[0] < 0.6 && soft[2] > 0.1, "T > 1 softens: {soft:?}");
        // p ∝ p^(1/2): 0.6^½ : 0.3^½ : 0.1^½.
        let z = 0.6f32.sqrt() + 0.3f32.sqrt() + 0.1f32.sqrt() + 1e-6;
        assert!((soft[0] - 0.6f32.sqrt() / z).abs() < 1e-4, "{soft:?}");
    }

    #[test]
    fn a_temperature_outside_its_range_is_refused() {
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY, 1000.0] {
            assert!(ClassCalibration::new(t).is_err(), "{t}");
        }
    }

    #[test]
    fn runner_up_is_the_second_most_probable_class() {
        let mut p = vec![0.0f32; 10];
        p[ObjectClass::Pen.index()] = 0.5;
        p[ObjectClass::Screwdriver.index()] = 0.3;
        p[ObjectClass::Hammer.index()] = 0.2;
        assert_eq!(pen(p).runner_up(), (ObjectClass::Screwdriver, 0.3));
    }

    #[test]
    fn orientation_candidates_split_the_circle_into_the_read_half_and_the_opposite_one() {
        let mut o = vec![0.0f32; 36];
        o[3] = 0.5;
        o[4] = 0.1;
        o[21] = 0.3; // 180° from bin 3
        o[22] = 0.1;
        let c = reading(ObjectClass::Pen, vec![0.1; 10], o);
        let [first, second] = c.orientation_candidates().unwrap();
        assert_eq!((first.bin.index(), second.bin.index()), (3, 21));
        assert!((first.probability - 0.6).abs() < 1e-6 && (second.probability - 0.4).abs() < 1e-6, "{first:?} {second:?}");
        let bottle = reading(ObjectClass::Bottle, vec![0.1; 10], vec![1.0 / 36.0; 36]);
        assert!(bottle.orientation_candidates().is_none());
    }
}
