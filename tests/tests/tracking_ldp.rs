//! The constrained least squares of the arm law (`tracking::ldp`) against brute-force
//! active-set enumeration: every subset of rows solved as an equality-constrained problem by
//! LU, the feasible KKT point with non-negative multipliers the least.

use nalgebra::{SMatrix, SVector};
use spacearm_core::tracking::ldp::{QpError, Rows, Var, solve};
use spacearm_tests::kinematics_ref::Rng;

/// Brute force: the feasible KKT point over every subset of at most 4 active rows.
fn brute_force(
    h: &SMatrix<f64, 4, 4>,
    c: &Var<f64, 4>,
    g: &[Var<f64, 4>],
    b: &[f64],
) -> Option<Var<f64, 4>> {
    let m = g.len();
    let mut best: Option<(f64, Var<f64, 4>)> = None;
    for mask in 0u32..(1 << m) {
        let act: Vec<usize> = (0..m).filter(|i| mask & (1 << i) != 0).collect();
        if act.len() > 4 {
            continue;
        }
        // KKT: [H Aᵀ; A 0] [y; λ] = [−c; b_A], padded to 8×8 with identity.
        let k = 4 + act.len();
        let mut kkt = SMatrix::<f64, 8, 8>::identity();
        let mut rhs = SVector::<f64, 8>::zeros();
        for i in 0..k {
            kkt[(i, i)] = 0.0;
        }
        for i in 0..4 {
            for j in 0..4 {
                kkt[(i, j)] = h[(i, j)];
            }
            rhs[i] = -c[i];
        }
        for (r, &a) in act.iter().enumerate() {
            for j in 0..4 {
                kkt[(4 + r, j)] = g[a][j];
                kkt[(j, 4 + r)] = g[a][j];
            }
            rhs[4 + r] = b[a];
        }
        let Some(sol) = kkt.lu().solve(&rhs) else {
            continue;
        };
        let y = Var::<f64, 4>::from_fn(|i, _| sol[i]);
        let feasible = g.iter().zip(b).all(|(gi, &bi)| gi.dot(&y) <= bi + 1e-9);
        let dual_ok = (0..act.len()).all(|r| sol[4 + r] >= -1e-9);
        if feasible && dual_ok {
            let f = 0.5 * y.dot(&(h * y)) + c.dot(&y);
            if best.is_none_or(|(bf, _)| f < bf) {
                best = Some((f, y));
            }
        }
    }
    best.map(|(_, y)| y)
}

#[test]
fn constrained_least_squares_matches_brute_force_enumeration() {
    let mut rng = Rng::new(0x1d9);
    let (mut solved, mut infeasible, mut bound) = (0, 0, 0);
    for case in 0..400 {
        let a = SMatrix::<f64, 4, 4>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let h = a * a.transpose() + SMatrix::<f64, 4, 4>::identity() * rng.uniform(1e-3, 1.0);
        let c = Var::<f64, 4>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let m = 2 + (rng.next_u64() % 7) as usize;
        let g: Vec<Var<f64, 4>> = (0..m)
            .map(|_| Var::<f64, 4>::from_fn(|_, _| rng.uniform(-1.0, 1.0)))
            .collect();
        let b: Vec<f64> = (0..m).map(|_| rng.uniform(-0.6, 0.6)).collect();
        let mut rows = Rows::<f64, 4>::new();
        for (gi, &bi) in g.iter().zip(&b) {
            assert!(rows.push(*gi, bi));
        }
        let want = brute_force(&h, &c, &g, &b);
        match (solve(&h, &c, &rows), want) {
            (Ok(s), Some(y)) => {
                assert!(
                    (s.y - y).norm() < 1e-8 * (1.0 + y.norm()),
                    "case {case}: {:?} vs {y:?}",
                    s.y
                );
                solved += 1;
                bound += usize::from(s.active > 0);
            }
            // No solution exists: the solver must not claim one (it may also give up).
            (Err(QpError::Infeasible | QpError::NotConverged), None) => infeasible += 1,
            (got, want) => panic!("case {case}: solver {got:?}, brute force {want:?}"),
        }
    }
    println!(
        "{solved} solved ({bound} with binding rows), {infeasible} infeasible, all as brute force says"
    );
    assert!(solved > 100 && bound > 50 && infeasible > 10);
}
