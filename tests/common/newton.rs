//! An independent loop solver for the tests: Newton-Raphson on the 6-vector closure residual
//! with a central finite-difference Jacobian.
//!
//! It uses nothing of the library but forward kinematics: [`ClosedLoop::chain_frame`] (the frame
//! carried by joints 1-8) and [`ClosedLoop::desired_frame`] (the frame carried by joint 9). No
//! joint screws, no Jacobian, no series, no follower.

use nalgebra::{Matrix6, Vector6};
use wristcross::kinematics::joints::J9;
use wristcross::kinematics::{ClosedLoop, LoopPosture};

/// Step of the central-difference Jacobian (rad). The columns are then accurate to about
/// `h²·|f'''| + 1e-16/h ≈ 1e-9` relative, which only slows Newton's quadratic convergence to a
/// linear one with a rate of about 1e-9: still a few iterations to 1e-14.
pub const JACOBIAN_STEP: f64 = 1e-7;
/// Convergence threshold on the residual norm (rad and m mixed, as the brief asks).
pub const TOLERANCE: f64 = 1e-14;
const MAX_ITERATIONS: usize = 60;

/// The closure residual `W⁻¹ D` as a 6-vector: rotation vector (rad), then translation (m), in
/// the chain frame. Zero when the loop is closed.
pub fn residual6(lp: &ClosedLoop, q: &LoopPosture) -> Vector6<f64> {
    let w = lp.chain_frame(q);
    let d = lp.desired_frame(q[J9]);
    let r = w.inverse() * d;
    let a = r.rotation.scaled_axis();
    let t = r.translation.vector;
    Vector6::new(a.x, a.y, a.z, t.x, t.y, t.z)
}

/// The finite-difference Jacobian of [`residual6`] with respect to the `unknowns`.
pub fn fd_jacobian(lp: &ClosedLoop, q: &LoopPosture, unknowns: &[usize; 6]) -> Matrix6<f64> {
    let mut jac = Matrix6::zeros();
    for (c, &j) in unknowns.iter().enumerate() {
        let mut qp = *q;
        let mut qm = *q;
        qp[j] += JACOBIAN_STEP;
        qm[j] -= JACOBIAN_STEP;
        let col = (residual6(lp, &qp) - residual6(lp, &qm)) / (2.0 * JACOBIAN_STEP);
        jac.set_column(c, &col);
    }
    jac
}

/// A converged solution.
#[derive(Clone, Copy, Debug)]
pub struct Solution {
    /// The closed posture.
    pub q: LoopPosture,
    /// Final residual norm.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// `‖J⁻¹‖∞` at the solution: a joint error bound per unit of residual, so that the joint
    /// angles are exact to about `residual · sensitivity` (rad).
    pub sensitivity: f64,
}

/// Solves the loop for the six `unknowns` (0-based loop joint indices) from `guess`, every other
/// joint held at its value in `guess`, until `‖residual‖ < 1e-14`.
pub fn solve(
    lp: &ClosedLoop,
    guess: &LoopPosture,
    unknowns: &[usize; 6],
) -> Result<Solution, String> {
    let mut q = *guess;
    let mut best = f64::INFINITY;
    for iterations in 0..MAX_ITERATIONS {
        let r = residual6(lp, &q);
        let norm = r.norm();
        best = best.min(norm);
        let jac = fd_jacobian(lp, &q, unknowns);
        if norm < TOLERANCE {
            let inv = jac
                .try_inverse()
                .ok_or_else(|| "singular Jacobian at the solution".to_string())?;
            let sensitivity = inv
                .row_iter()
                .map(|row| row.iter().map(|x| x.abs()).sum::<f64>())
                .fold(0.0, f64::max);
            return Ok(Solution {
                q,
                residual: norm,
                iterations,
                sensitivity,
            });
        }
        let dx = jac
            .lu()
            .solve(&(-r))
            .ok_or_else(|| format!("singular Jacobian at iteration {iterations}"))?;
        // keep each update within 0.2 rad, where the linearisation is good
        let scale = (0.2 / dx.amax().max(1e-300)).min(1.0);
        for (c, &j) in unknowns.iter().enumerate() {
            q[j] += dx[c] * scale;
        }
    }
    Err(format!(
        "Newton did not reach {TOLERANCE:e} in {MAX_ITERATIONS} iterations (best {best:e})"
    ))
}
