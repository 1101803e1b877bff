//! Time parameterisation: the arm stops at every waypoint, and each straight joint-space segment
//! follows a trapezoidal (or triangular) speed profile of its path parameter s ∈ [0, 1], with
//! ṡ ≤ min_i v_i / |Δq_i| and s̈ ≤ min_i a_i / |Δq_i|, so no axis exceeds its velocity or
//! acceleration limit anywhere.

use serde::Serialize;

/// A waypoint and when the arm is there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectoryPoint {
    /// Time since the motion began (s).
    pub t: f64,
    /// A1 … A6 (radians).
    pub joints: [f64; 6],
}

/// One segment's profile of s: the peak speed, the acceleration and the duration.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Profile {
    peak: f64,
    accel: f64,
    duration: f64,
}

impl Profile {
    /// The fastest rest-to-rest profile covering s ∈ [0, 1] with |ṡ| ≤ `v` and |s̈| ≤ `a`.
    fn new(v: f64, a: f64) -> Self {
        if v.is_infinite() || a.is_infinite() {
            return Profile { peak: 0.0, accel: 0.0, duration: 0.0 };
        }
        if v * v / a >= 1.0 {
            // Triangular: accelerate to the middle, brake to the end.
            let peak = a.sqrt();
            Profile { peak, accel: a, duration: 2.0 / peak }
        } else {
            Profile { peak: v, accel: a, duration: 1.0 / v + v / a }
        }
    }

    /// s at time t ∈ [0, duration].
    fn s(&self, t: f64) -> f64 {
        if self.duration == 0.0 {
            return 1.0;
        }
        let ramp = self.peak / self.accel;
        let t = t.clamp(0.0, self.duration);
        if t < ramp {
            0.5 * self.accel * t * t
        } else if t > self.duration - ramp {
            let r = self.duration - t;
            1.0 - 0.5 * self.accel * r * r
        } else {
            0.5 * self.accel * ramp * ramp + self.peak * (t - ramp)
        }
    }
}

/// A timed joint path: waypoints, stops at each, trapezoidal profiles in between.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    points: Vec<TrajectoryPoint>,
    profiles: Vec<Profile>,
}

impl Trajectory {
    /// Times `waypoints` (at least one) within `velocity` and `acceleration` limits per axis.
    pub fn new(waypoints: &[[f64; 6]], velocity: &[f64; 6], acceleration: &[f64; 6]) -> Self {
        let mut points = vec![TrajectoryPoint { t: 0.0, joints: waypoints[0] }];
        let mut profiles = Vec::new();
        for w in waypoints.windows(2) {
            let (mut v, mut a) = (f64::INFINITY, f64::INFINITY);
            for i in 0..6 {
                let d = (w[1][i] - w[0][i]).abs();
                if d > 0.0 {
                    v = v.min(velocity[i] / d);
                    a = a.min(acceleration[i] / d);
                }
            }
            let profile = Profile::new(v, a);
            let t = points.last().map_or(0.0, |p| p.t) + profile.duration;
            points.push(TrajectoryPoint { t, joints: w[1] });
            profiles.push(profile);
        }
        Trajectory { points, profiles }
    }

    /// The waypoints with their times.
    pub fn points(&self) -> &[TrajectoryPoint] {
        &self.points
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.t)
    }

    /// Summed joint-space length of the segments (Euclidean, radians).
    pub fn length_rad(&self) -> f64 {
        self.points.windows(2).map(|w| crate::rrt::distance(&w[0].joints, &w[1].joints)).sum()
    }

    /// The joints at time `t` (clamped to the trajectory's span).
    pub fn sample(&self, t: f64) -> [f64; 6] {
        let i = self.points.partition_point(|p| p.t <= t).clamp(1, self.points.len().max(2) - 1);
        if self.points.len() == 1 {
            return self.points[0].joints;
        }
        let (a, b) = (&self.points[i - 1], &self.points[i]);
        let s = self.profiles[i - 1].s(t - a.t);
        if s >= 1.0 {
            return b.joints;
        }
        crate::edge::lerp(&a.joints, &b.joints, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_velocity_and_acceleration_stay_within_the_limits() {
        let waypoints = [[0.0; 6], [1.0, -0.5, 0.2, 0.0, 0.0, 0.0], [1.0, -0.5, 0.2, 0.01, 0.0, 0.0], [0.0, 0.3, 0.0, 1.0, -1.0, 2.0]];
        let (v, a) = ([1.0, 0.8, 1.0, 1.2, 1.2, 2.0], [5.0, 4.0, 5.0, 6.0, 6.0, 10.0]);
        let traj = Trajectory::new(&waypoints, &v, &a);
        let dt = 1e-3;
        let n = (traj.duration() / dt) as usize;
        let q: Vec<[f64; 6]> = (0..=n).map(|k| traj.sample(k as f64 * dt)).collect();
        for k in 1..q.len() - 1 {
            for i in 0..6 {
                let vel = (q[k + 1][i] - q[k - 1][i]) / (2.0 * dt);
                let acc = (q[k + 1][i] - 2.0 * q[k][i] + q[k - 1][i]) / (dt * dt);
                assert!(vel.abs() <= v[i] * 1.001, "axis {i} at {k}: {vel}");
                assert!(acc.abs() <= a[i] * 1.01, "axis {i} at {k}: {acc}");
            }
        }
        for p in traj.points() {
            assert_eq!(traj.sample(p.t), p.joints);
        }
        assert!(traj.duration() > 0.0);
    }
}
