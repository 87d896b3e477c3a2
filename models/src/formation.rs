//! Target formations: the points `c_i` whose differences are the desired
//! relative vectors `c_ji = c_j − c_i` of (2), and the pair ordering of (9).

use crate::error::{finite, positive, ModelError, Result};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A planar vector (positions, target points, inputs).
pub type Vec2 = Vector2<f64>;

/// A target shape of N ≥ 2 distinct, finite points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Formation {
    points: Vec<Vec2>,
}

impl Formation {
    /// N points equally spaced on a circle of the given radius, agent 1 on the positive x axis
    /// (Example 1 of the paper: radius 6 m, N = 4, 6, 8).
    pub fn circle(n: usize, radius: f64) -> Result<Self> {
        positive("circle radius", radius)?;
        if n < 2 {
            return Err(ModelError::TooFewAgents(n));
        }
        check_scale("the circle radius", n, radius)?;
        let points = (0..n)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                Vec2::new(radius * a.cos(), radius * a.sin())
            })
            .collect();
        Self::from_points(points)
    }

    /// Any shape: N ≥ 2 finite points within [`max_coordinate`], no two coincident.
    pub fn from_points(points: Vec<Vec2>) -> Result<Self> {
        if points.len() < 2 {
            return Err(ModelError::TooFewAgents(points.len()));
        }
        for (i, p) in points.iter().enumerate() {
            finite(&format!("x of formation point {}", i + 1), p.x)?;
            finite(&format!("y of formation point {}", i + 1), p.y)?;
        }
        check_scale("the largest |x| or |y| of the formation points", points.len(), largest_coordinate(&points))?;
        // coincident points are neighbours once sorted: O(N log N), not O(N²); `+ 0.0` makes
        // −0 and +0 (equal points) one key
        let key = |k: usize| (points[k].x + 0.0, points[k].y + 0.0);
        let mut order: Vec<usize> = (0..points.len()).collect();
        order.sort_by(|&a, &b| key(a).0.total_cmp(&key(b).0).then(key(a).1.total_cmp(&key(b).1)));
        if let Some(w) = order.windows(2).find(|w| points[w[0]] == points[w[1]]) {
            let (i, j) = (w[0].min(w[1]), w[0].max(w[1]));
            return Err(ModelError::CoincidentPoints { i: i + 1, j: j + 1, x: points[i].x, y: points[i].y });
        }
        Ok(Self { points })
    }

    /// The toolkit's own 12-agent shape for Example 2 (the paper's is only drawn):
    /// two concentric hexagons, the inner one of radius 3 m, the outer one of radius 6 m
    /// turned by 30°, agents 1–6 inner and 7–12 outer, each counter-clockwise from the x axis.
    pub fn twelve() -> Self {
        let ring = |r: f64, offset: f64| {
            (0..6).map(move |k| {
                let a = offset + std::f64::consts::PI * k as f64 / 3.0;
                Vec2::new(r * a.cos(), r * a.sin())
            })
        };
        let points = ring(3.0, 0.0).chain(ring(6.0, std::f64::consts::PI / 6.0)).collect();
        Self { points }
    }

    /// The number of agents N.
    pub fn n(&self) -> usize {
        self.points.len()
    }

    /// The target points `c_i`.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// (2): `c_ji = c_j − c_i`.
    pub fn c(&self, j: usize, i: usize) -> Vec2 {
        self.points[j] - self.points[i]
    }

    /// `Σ_k c_ki = Σ_k c_k − N c_i`, the sum that enters `h_i` of (13) and (18).
    pub fn sum_c_into(&self, i: usize) -> Vec2 {
        let total: Vec2 = self.points.iter().sum();
        total - self.points[i] * self.n() as f64
    }

    /// `Σ_j Σ_i ‖c_ji‖²`: Assumption 1's sum evaluated at the target shape; the default `H`.
    pub fn assumption1_sum_at_target(&self) -> f64 {
        let n = self.n();
        (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| self.c(j, i).norm_squared()).sum()
    }

    /// The ordered pairs `(j, i)`, `j ≠ i`, in the order of (9).
    pub fn pairs(&self) -> PairOrder {
        PairOrder::new(self.n())
    }
}

/// Room left above the cost of a start for the transients of a run (a factor on J).
pub const COST_HEADROOM: f64 = 1e6;

/// The largest coordinate magnitude (m) of N agents for which the cost J, a sum of N³ squared
/// distances each at most (2·max|coordinate|)², stays a finite float with a factor
/// [`COST_HEADROOM`] to spare: `√(f64::MAX / (10⁶ N³)) / 2` (8.4e149 m at N = 4).
pub fn max_coordinate(n: usize) -> f64 {
    let n = n.max(2) as f64;
    (f64::MAX / (COST_HEADROOM * n * n * n)).sqrt() / 2.0
}

/// The largest |x| or |y| of `points`.
pub fn largest_coordinate(points: &[Vec2]) -> f64 {
    points.iter().map(|p| p.x.abs().max(p.y.abs())).fold(0.0, f64::max)
}

/// Refuses coordinates (`what`, of N agents) beyond [`max_coordinate`]: their cost J could not
/// be represented, so a run would report overflow as divergence.
pub fn check_scale(what: &str, n: usize, largest: f64) -> Result<()> {
    let limit = max_coordinate(n);
    if largest > limit {
        return Err(ModelError::OutOfScale { what: what.into(), value: largest, limit, n });
    }
    Ok(())
}

/// The ordering of (9): grouped by the second index i, inside a group by j, skipping j = i:
/// `(2,1), (3,1), …, (N,1), (1,2), (3,2), …` (0-based here).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PairOrder {
    n: usize,
}

impl PairOrder {
    /// The pair order (9) of N agents (N ≥ 2 for any pair to exist).
    pub fn new(n: usize) -> Self {
        Self { n }
    }

    /// `N̄ = N(N − 1)`.
    pub fn len(&self) -> usize {
        self.n * (self.n - 1)
    }

    /// True when there are no pairs (N < 2).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Position of pair `(j, i)` in (9).
    pub fn index(&self, j: usize, i: usize) -> usize {
        debug_assert!(j != i && j < self.n && i < self.n);
        i * (self.n - 1) + if j < i { j } else { j - 1 }
    }

    /// The pair `(j, i)` at position `a` of (9).
    pub fn pair(&self, a: usize) -> (usize, usize) {
        let i = a / (self.n - 1);
        let r = a % (self.n - 1);
        let j = if r < i { r } else { r + 1 };
        (j, i)
    }

    /// The pairs `(j, i)` in the order of (9).
    pub fn iter(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.len()).map(|a| self.pair(a))
    }

    /// Column labels `tau_j_i` (1-based) of a delay table, in the order of (9).
    pub fn delay_labels(&self) -> Vec<String> {
        self.iter().map(|(j, i)| format!("tau_{}_{}", j + 1, i + 1)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_order_matches_equation_9() {
        let p = PairOrder::new(4);
        let listed: Vec<_> = p.iter().map(|(j, i)| (j + 1, i + 1)).collect();
        assert_eq!(
            listed,
            vec![(2, 1), (3, 1), (4, 1), (1, 2), (3, 2), (4, 2), (1, 3), (2, 3), (4, 3), (1, 4), (2, 4), (3, 4)]
        );
        for a in 0..p.len() {
            let (j, i) = p.pair(a);
            assert_eq!(p.index(j, i), a);
        }
    }

    #[test]
    fn bad_formations_are_errors() {
        assert_eq!(Formation::circle(1, 6.0), Err(ModelError::TooFewAgents(1)));
        assert!(matches!(Formation::circle(4, f64::NAN), Err(ModelError::NotFinite { .. })));
        assert!(matches!(Formation::circle(4, -1.0), Err(ModelError::NotPositive { .. })));
        let same = vec![Vec2::new(1.0, 2.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 2.0)];
        assert!(matches!(Formation::from_points(same), Err(ModelError::CoincidentPoints { i: 1, j: 3, .. })));
    }

    #[test]
    fn twelve_is_valid_and_has_twelve_agents() {
        let f = Formation::twelve();
        assert_eq!(f.n(), 12);
        assert!(Formation::from_points(f.points().to_vec()).is_ok());
    }

    #[test]
    fn sum_c_into_matches_direct_sum() {
        let f = Formation::twelve();
        for i in 0..f.n() {
            let direct: Vec2 = (0..f.n()).map(|k| f.c(k, i)).sum();
            assert!((direct - f.sum_c_into(i)).norm() < 1e-12);
        }
    }
}
