//! Smooth 1-D profiles through random control points, and small interpolation helpers.

/// A monotone piecewise-cubic (Fritsch–Carlson) interpolant through knots `(t, value)` with
/// strictly increasing `t`. Monotone segments stay monotone, so a profile never overshoots
/// its control points (no negative radii between positive knots). Outside the knot range it
/// holds the end values.
#[derive(Debug, Clone)]
pub(crate) struct Profile {
    t: Vec<f64>,
    v: Vec<f64>,
    slope: Vec<f64>,
}

impl Profile {
    pub(crate) fn new(knots: &[(f64, f64)]) -> Self {
        let t: Vec<f64> = knots.iter().map(|k| k.0).collect();
        let v: Vec<f64> = knots.iter().map(|k| k.1).collect();
        let n = t.len();
        debug_assert!(n >= 2 && t.windows(2).all(|w| w[1] > w[0]));
        let secant: Vec<f64> = (0..n - 1).map(|i| (v[i + 1] - v[i]) / (t[i + 1] - t[i])).collect();
        let mut slope = vec![0.0; n];
        slope[0] = secant[0];
        slope[n - 1] = secant[n - 2];
        for i in 1..n - 1 {
            slope[i] = if secant[i - 1] * secant[i] <= 0.0 { 0.0 } else { 0.5 * (secant[i - 1] + secant[i]) };
        }
        for i in 0..n - 1 {
            if secant[i] == 0.0 {
                slope[i] = 0.0;
                slope[i + 1] = 0.0;
                continue;
            }
            let a = slope[i] / secant[i];
            let b = slope[i + 1] / secant[i];
            let h = a * a + b * b;
            if h > 9.0 {
                let s = 3.0 / h.sqrt();
                slope[i] = s * a * secant[i];
                slope[i + 1] = s * b * secant[i];
            }
        }
        Self { t, v, slope }
    }

    pub(crate) fn eval(&self, x: f64) -> f64 {
        let n = self.t.len();
        if x <= self.t[0] {
            return self.v[0];
        }
        if x >= self.t[n - 1] {
            return self.v[n - 1];
        }
        let i = self.t.partition_point(|&t| t <= x) - 1;
        let h = self.t[i + 1] - self.t[i];
        let s = (x - self.t[i]) / h;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.v[i] + h10 * h * self.slope[i] + h01 * self.v[i + 1] + h11 * h * self.slope[i + 1]
    }
}

/// `count + 1` evenly spaced values from `a` to `b` inclusive.
pub(crate) fn steps(a: f64, b: f64, count: usize) -> impl Iterator<Item = f64> {
    (0..=count).map(move |i| a + (b - a) * i as f64 / count as f64)
}

/// Hermite smoothstep of `x` between edges `a < b` (0 below, 1 above).
pub(crate) fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let s = ((x - a) / (b - a)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_passes_through_knots_and_does_not_overshoot() {
        let p = Profile::new(&[(0.0, 1.0), (1.0, 3.0), (2.0, 3.2), (3.0, 0.5)]);
        for (t, v) in [(0.0, 1.0), (1.0, 3.0), (2.0, 3.2), (3.0, 0.5)] {
            assert!((p.eval(t) - v).abs() < 1e-12);
        }
        for x in steps(0.0, 3.0, 300) {
            let v = p.eval(x);
            assert!((0.5..=3.2 + 1e-12).contains(&v), "overshoot {v} at {x}");
        }
        assert_eq!(p.eval(-1.0), 1.0);
        assert_eq!(p.eval(9.0), 0.5);
    }
}
