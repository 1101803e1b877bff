use serde::Serialize;

/// Foxglove `time` / `duration`: whole seconds and nanoseconds in `[0, 1e9)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Stamp {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds past `sec`, below 10⁹.
    pub nsec: u32,
}

impl Stamp {
    /// Splits a nanosecond count.
    pub fn from_nanos(ns: u64) -> Self {
        Self { sec: ns / 1_000_000_000, nsec: (ns % 1_000_000_000) as u32 }
    }

    /// The zero duration (Foxglove: an entity that lives until replaced).
    pub const ZERO: Stamp = Stamp { sec: 0, nsec: 0 };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_seconds_and_nanoseconds() {
        assert_eq!(Stamp::from_nanos(3_000_000_007), Stamp { sec: 3, nsec: 7 });
        assert_eq!(Stamp::from_nanos(999_999_999), Stamp { sec: 0, nsec: 999_999_999 });
    }
}
