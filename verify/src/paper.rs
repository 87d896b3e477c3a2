//! Every number the paper states, in one place (Section 6 unless noted). Checkers, the report
//! and the tests read them from here; nothing here is computed, and nothing computed is here.

/// Example 1's decay rate: "approximately 300 s" settling time, β = 0.01 (1/s).
pub const EXAMPLE1_BETA: f64 = 0.01;

/// Example 1's circle radius (m).
pub const EXAMPLE1_RADIUS: f64 = 6.0;

/// Example 1's delay range `120 s ≤ τ_ji(t) ≤ 180 s` (δ = 60 s, τ̄ = 150 s).
pub const EXAMPLE1_DELAYS: (f64, f64) = (120.0, 180.0);

/// Example 1's "average delay 150s" (the centre τ̄ of [`EXAMPLE1_DELAYS`]).
pub const EXAMPLE1_MEAN_DELAY: f64 = 150.0;

/// Example 2's delay range `60 s ≤ τ_ji(t) ≤ 90 s`.
pub const EXAMPLE2_DELAYS: (f64, f64) = (60.0, 90.0);

/// "all three systems become unstable for delays larger than 150 s using \[9\] with any control
/// gain K larger than those values" (γ = 0), in seconds.
pub const GAMMA0_UNSTABLE_ABOVE: f64 = 150.0;

/// "the total number of iterations between Algorithm 1 and Algorithm 2 ranges between 200 − 300".
pub const LMI_SOLVES: (usize, usize) = (200, 300);

/// "the number of iterations in Algorithm 2 ranges between 15 − 25".
pub const ALGORITHM2_ITERATIONS: (usize, usize) = (15, 25);

/// One circle of Example 1: N agents on the circle of radius [`EXAMPLE1_RADIUS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Example1Circle {
    /// The number of agents.
    pub n: usize,
    /// "a minimum gain K = 2.5·10⁻³, 1.7·10⁻³ and 1.3·10⁻³ are necessary" (K > β/N, rounded).
    pub minimum_gain: f64,
    /// The gain Algorithm 2 gives (Figs 4–5: K = 5.0·10⁻³, 3.3·10⁻³, 2.6·10⁻³).
    pub designed_gain: f64,
}

/// Example 1's three circles, N = 4, 6, 8.
pub const EXAMPLE1: [Example1Circle; 3] = [
    Example1Circle { n: 4, minimum_gain: 2.5e-3, designed_gain: 5.0e-3 },
    Example1Circle { n: 6, minimum_gain: 1.7e-3, designed_gain: 3.3e-3 },
    Example1Circle { n: 8, minimum_gain: 1.3e-3, designed_gain: 2.6e-3 },
];

/// A gain Algorithm 2 gives for Example 2's 12-agent shape at a decay rate β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Example2Design {
    /// The decay rate (1/s).
    pub beta: f64,
    /// The designed gain (1/s).
    pub designed_gain: f64,
}

/// Example 2's designs: K = 1.7·10⁻³ at β = 0.01, K = 1.6·10⁻² at β = 0.1.
pub const EXAMPLE2: [Example2Design; 2] =
    [Example2Design { beta: 0.01, designed_gain: 1.7e-3 }, Example2Design { beta: 0.1, designed_gain: 1.6e-2 }];

/// Example 2's three simulated gains (Figs 7–8: slow, best, too fast), with the paper's
/// printing of each (`0.4·10⁻³`).
pub const EXAMPLE2_RUN_GAINS: [(f64, &str); 3] = [(0.4e-3, "0.4e-3"), (1.7e-3, "1.7e-3"), (10e-3, "10e-3")];

/// The designed gain of Example 1's circle with `n` agents, if the paper gives one.
pub fn example1_gain(n: usize) -> Option<f64> {
    EXAMPLE1.iter().find(|c| c.n == n).map(|c| c.designed_gain)
}

/// A gain as the paper prints it: two significant digits, `5.0e-3`.
pub fn printed(x: f64) -> String {
    format!("{x:.1e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_minimum_gains_are_beta_over_n_rounded() {
        for c in EXAMPLE1 {
            let beta_over_n = EXAMPLE1_BETA / c.n as f64;
            assert!(c.minimum_gain >= beta_over_n * 0.99 && c.minimum_gain <= beta_over_n * 1.05, "{c:?}");
        }
    }

    #[test]
    fn printed_gains_read_as_the_paper_prints_them() {
        assert_eq!(printed(5.0e-3), "5.0e-3");
        assert_eq!(printed(1.6e-2), "1.6e-2");
        assert_eq!(printed(example1_gain(6).unwrap()), "3.3e-3");
    }
}
