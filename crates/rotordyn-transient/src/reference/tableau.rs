//! The Dormand–Prince 5(4) embedded Runge–Kutta pair (Dormand & Prince
//! 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5): seven stages,
//! the last evaluated at the step's end point (first same as last), a
//! fifth-order solution `b` and a fourth-order one `b̂` for the error
//! estimate. The order conditions are checked by a test.

/// Nodes cᵢ.
pub(super) const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Coefficients aᵢⱼ (row i, j < i).
pub(super) const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Fifth-order weights bᵢ (the last row of `A`, stage 7 weight 0).
pub(super) const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Fourth-order weights b̂ᵢ.
pub(super) const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ bᵢ cᵢ^(k−1) = 1/k (quadrature conditions) and the row sums
    /// Σⱼ aᵢⱼ = cᵢ; the three-stage conditions up to order 5 through the
    /// standard "trees" Σ bᵢ aᵢⱼ cⱼ^q = 1/((q+1)(q+2)), Σ bᵢ cᵢ aᵢⱼ cⱼ = 1/8
    /// and Σ bᵢ aᵢⱼ aⱼₖ cₖ = 1/24.
    #[test]
    fn the_tableau_satisfies_its_order_conditions() {
        for i in 0..7 {
            let row: f64 = A[i].iter().sum();
            assert!((row - C[i]).abs() < 1e-14, "row {i}");
        }
        let quad = |b: &[f64; 7], k: i32| -> f64 { (0..7).map(|i| b[i] * C[i].powi(k - 1)).sum() };
        for k in 1..=5 {
            assert!((quad(&B, k) - 1.0 / k as f64).abs() < 1e-14, "b, order {k}");
        }
        for k in 1..=4 {
            assert!(
                (quad(&B_HAT, k) - 1.0 / k as f64).abs() < 1e-14,
                "b̂, order {k}"
            );
        }
        // b̂ is order 4, not 5: its fifth quadrature condition fails
        assert!((quad(&B_HAT, 5) - 0.2).abs() > 1e-6);
        let aij = |i: usize, j: usize| if j < 6 { A[i][j] } else { 0.0 };
        let tree = |q: i32| -> f64 {
            (0..7)
                .map(|i| B[i] * (0..7).map(|j| aij(i, j) * C[j].powi(q)).sum::<f64>())
                .sum()
        };
        for q in 1..=3 {
            let want = 1.0 / (((q + 1) * (q + 2)) as f64);
            assert!((tree(q) - want).abs() < 1e-14, "Σ b a c^{q}");
        }
        let t8: f64 = (0..7)
            .map(|i| B[i] * C[i] * (0..7).map(|j| aij(i, j) * C[j]).sum::<f64>())
            .sum();
        assert!((t8 - 1.0 / 8.0).abs() < 1e-14);
        let t24: f64 = (0..7)
            .map(|i| {
                B[i] * (0..7)
                    .map(|j| aij(i, j) * (0..7).map(|k| aij(j, k) * C[k]).sum::<f64>())
                    .sum::<f64>()
            })
            .sum();
        assert!((t24 - 1.0 / 24.0).abs() < 1e-14);
    }
}
