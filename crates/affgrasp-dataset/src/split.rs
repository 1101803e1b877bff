use crate::{SampleSpec, View};
use affgrasp_core::{ObjectClass, OrientationBin};

/// Which side of the 70/30 instance split an object belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// The 70 % of instances the networks are trained on.
    Train,
    /// The 30 % of instances held out for evaluation.
    Test,
}

/// SplitMix64: a fixed, well-mixed hash so the split and the drawn orientations never change.
pub(crate) fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// The split of instance `seed` of `class`: 70 % train, 30 % test, by a hash of both.
pub fn split_of(class: ObjectClass, seed: u64) -> Split {
    if mix(seed ^ mix(class.index() as u64 + 1)) % 100 < 70 {
        Split::Train
    } else {
        Split::Test
    }
}

/// The instance seeds `0..objects_per_class` of `class` that fall in `split`.
pub fn instances(class: ObjectClass, objects_per_class: u64, split: Split) -> Vec<u64> {
    (0..objects_per_class).filter(|&s| split_of(class, s) == split).collect()
}

/// Which samples to make: instances `0..objects_per_class` of every class in `split`, each seen
/// at an orientation drawn from `epoch` (so every epoch sees new rotations), fully or partially.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DatasetPlan {
    /// Instances `0..objects_per_class` of every class are considered.
    pub objects_per_class: u64,
    /// Only the instances that fall in this split are kept.
    pub split: Split,
    /// Partial views (each from a drawn viewpoint) rather than full views.
    pub partial: bool,
    /// Draws the orientations (and viewpoints); a new epoch gives new ones.
    pub epoch: u64,
}

/// The samples of a plan, class by class, instance ascending.
pub fn dataset_specs(plan: &DatasetPlan) -> Vec<SampleSpec> {
    let mut out = Vec::new();
    for class in ObjectClass::ALL {
        for seed in instances(class, plan.objects_per_class, plan.split) {
            let h = mix(seed ^ mix(class.index() as u64 + 101) ^ mix(plan.epoch + 7));
            let ort = OrientationBin::new((h % OrientationBin::COUNT as u64) as u32).expect("in range");
            let view = if plan.partial { View::Partial { view_seed: mix(h) } } else { View::Full };
            out.push(SampleSpec { class, instance: seed, orientation: ort, view });
        }
    }
    out
}

/// How the samples of a plan are seen besides the paper's full and sphere partial views: the
/// scan-like inputs of training augmentation (issue #18, item 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScanView {
    /// Partial views by the table-top depth camera ([`View::TableTop`]).
    TableTop,
    /// Whole surfaces degraded as a scan ([`View::Scan`]).
    Scan,
}

/// The samples of `plan` seen as `view` instead: the same instances, orientations and view
/// seeds as [`dataset_specs`] with `partial` set, so a run can mix the cameras over one pass.
pub fn scan_view_specs(plan: &DatasetPlan, view: ScanView) -> Vec<SampleSpec> {
    dataset_specs(&DatasetPlan { partial: true, ..*plan })
        .into_iter()
        .map(|s| match (s.view, view) {
            (View::Partial { view_seed }, ScanView::TableTop) => SampleSpec { view: View::TableTop { view_seed }, ..s },
            (View::Partial { view_seed }, ScanView::Scan) => SampleSpec { view: View::Scan { view_seed }, ..s },
            _ => s,
        })
        .collect()
}

/// The first instance seed of the calibration split. Training and test use instances
/// `0..objects_per_class` (1000 for the shipped weights), so instances from a million on are
/// neither.
pub const CALIBRATION_FIRST_INSTANCE: u64 = 1_000_000;

/// The calibration split: `objects_per_class` instances of every class from
/// [`CALIBRATION_FIRST_INSTANCE`] on, never trained or tested on, each at a drawn orientation and
/// seen fully or (`partial`) from a drawn viewpoint. `affgrasp eval` fits the class temperature
/// on it.
pub fn calibration_specs(objects_per_class: u64, partial: bool) -> Vec<SampleSpec> {
    let mut out = Vec::new();
    for class in ObjectClass::ALL {
        for seed in CALIBRATION_FIRST_INSTANCE..CALIBRATION_FIRST_INSTANCE + objects_per_class {
            let h = mix(seed ^ mix(class.index() as u64 + 211) ^ mix(u64::from(partial) + 13));
            let ort = OrientationBin::new((h % OrientationBin::COUNT as u64) as u32).expect("in range");
            let view = if partial { View::Partial { view_seed: mix(h) } } else { View::Full };
            out.push(SampleSpec { class, instance: seed, orientation: ort, view });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_is_seventy_thirty_and_disjoint() {
        for class in ObjectClass::ALL {
            let train = instances(class, 1000, Split::Train);
            let test = instances(class, 1000, Split::Test);
            assert_eq!(train.len() + test.len(), 1000);
            assert!((650..=750).contains(&train.len()), "{class}: {} train", train.len());
            assert!(train.iter().all(|s| !test.contains(s)));
        }
    }

    #[test]
    fn the_calibration_split_shares_no_instance_with_training_or_test() {
        let full = calibration_specs(5, false);
        let partial = calibration_specs(5, true);
        assert_eq!((full.len(), partial.len()), (50, 50));
        assert!(full.iter().chain(&partial).all(|s| s.instance >= CALIBRATION_FIRST_INSTANCE));
        assert!(full.iter().all(|s| s.view == View::Full) && partial.iter().all(|s| matches!(s.view, View::Partial { .. })));
        assert!(full.iter().map(|s| s.orientation).collect::<std::collections::HashSet<_>>().len() > 5, "orientations are drawn");
    }

    #[test]
    fn epochs_draw_new_orientations() {
        let plan = DatasetPlan { objects_per_class: 50, split: Split::Train, partial: false, epoch: 0 };
        let a = dataset_specs(&plan);
        let b = dataset_specs(&DatasetPlan { epoch: 1, ..plan });
        assert_eq!(a.len(), b.len());
        assert!(a.iter().zip(&b).any(|(x, y)| x.orientation != y.orientation));
        assert_eq!(a, dataset_specs(&plan));
    }
}
