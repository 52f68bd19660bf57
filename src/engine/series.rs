//! Power-series expansion of the closed loop by algorithmic differentiation of the joint
//! screws: Appendix A, Eqs. (A1)-(A5) (plain expansion) and Eqs. (A6)-(A12) (guided
//! displacement with one or several guiding coefficients and virtual displacements).
//!
//! For a step of length `t` along the path parameter, every joint rate and joint screw is a
//! power series, `Cⱼ(t) = Σ Cⱼ[k] tᵏ`, `Tⱼ(t) = Σ Tⱼ[k] tᵏ`. The twist of the link before joint
//! `i` is `T_Cᵢ = Σ_{j<i} Cⱼ Tⱼ` (A1, A3); screws move by `Ṫᵢ = T_Cᵢ × Tᵢ` (A2, A5); the loop
//! closes when `A C[k] + T_BC[k] = 0` (A4), solved for the passive joints' rates.
//!
//! **Order.** An expansion of order `p` gives the joint *angles* to `tᵖ`: rates `C[0..p-1]`,
//! screws `T[0..p]`. The truncation error of a step `h` is then `O(h^{p+1})` (tested in
//! `tests/series_convergence.rs`). The paper's default is 10.
//!
//! **Roles.** Each of the 9 loop joints is *passive* (solved; exactly six), *active* with a
//! prescribed rate polynomial (a locked joint is active with rate 0), or *guided*: its rate
//! coefficients are the guiding coefficients `γ[k]` (A6), chosen so that each virtual
//! displacement meets its side condition (A10-A12).
//!
//! **Virtual displacements** (Appendix A): rates `C_V(t)` with `Σ C_Vᵢ(t) Tᵢ(t) = 0` along the
//! actual path, driven by one active joint at unit rate (or by the substitute joint 6p of Section
//! 3.2, axis `ω7 × ω6` through the TCP, carried by the tool link), some joints locked and six
//! passive. Its side condition acts on one passive joint `z`: *hold* (`C_Vz[k+1] = 0`) or
//! *restore* (`C_Vz[1] = −C_Vz[0]/h`, then 0: a linear path to zero at `t = h`).
//!
//! Everything is on fixed-size stack arrays; nothing allocates per coefficient.

// The recursions index several coefficient arrays by the same joint and order numbers, as the
// equations do; iterator chains would hide the correspondence with the paper.
#![allow(clippy::needless_range_loop)]

use crate::error::SeriesError;
use crate::kinematics::closed_loop::LoopPosture;
use crate::kinematics::joints::{JointSet, Theta9Display, J1, J7, J9, LOOP_JOINTS};
use crate::kinematics::screw::Screw;
use nalgebra::{Matrix3, Vector3};

/// A floor for divisors that may be zero (in the divisor's unit): near the bottom of the
/// normal `f64` range (2.2e-308) and far below every quantity of the method, so it changes no
/// quotient but turns an exact zero into a huge, finite one.
pub(crate) const DIVISOR_FLOOR: f64 = 1e-300;

/// Highest order supported (of tasks and options too).
pub const MAX_ORDER: usize = 24;
/// Default order (the paper's, Section 1.1: "a 10th-order expansion").
pub const DEFAULT_ORDER: usize = 10;
/// Most guiding coefficients / virtual displacements at once.
pub(crate) const MAX_GUIDED: usize = 3;

const N: usize = LOOP_JOINTS;
const K: usize = MAX_ORDER + 2;

/// With one guided side condition, its 1×1 system (`solve_small`: the target joint's virtual
/// rate per unit guiding coefficient) is singular when that coefficient is below this in
/// magnitude (in its unit): near the bottom of the normal `f64` range, so that only a
/// coefficient that is zero but for rounding is refused; the value is empirical.
const SINGLE_GUIDE_ZERO: f64 = 1e-300;

/// What a joint does in an expansion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// Solved from the loop closure.
    Passive,
    /// Prescribed rate `c0 + c1 t + c2 t²` (a locked joint has all zero).
    Active([f64; 3]),
    /// Rate given by guiding coefficient number `r` (Eq. (A6)).
    Guided(usize),
}

impl Role {
    /// A locked joint.
    pub const LOCKED: Role = Role::Active([0.0; 3]);
    /// An active joint at constant rate `c`.
    pub fn rate(c: f64) -> Role {
        Role::Active([c, 0.0, 0.0])
    }
}

/// The joint that drives a virtual displacement at unit rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VirtualDriver {
    /// A loop joint (0-based index).
    Joint(usize),
    /// Joint 6p of Section 3.2: axis `ω7 × ω6` through the TCP, carried by the tool link.
    Joint6p,
}

/// The side condition on the targeted joint of a virtual displacement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SideCondition {
    /// `C_Vz(t)` keeps its initial value: `C_Vz[k+1] = 0` for all `k`.
    Hold,
    /// `C_Vz(t)` falls linearly to zero at `t = h`: `C_Vz[1] = −C_Vz[0]/h`, then 0.
    Restore {
        /// The step length over which to restore.
        over: f64,
    },
}

/// One virtual displacement (Appendix A, Eqs. (A10)-(A12)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VirtualDisplacement {
    /// The joint at unit rate.
    pub driver: VirtualDriver,
    /// `true` for the six joints solved; the others (but the driver) are locked.
    pub passive: [bool; N],
    /// The joint whose virtual rate the condition targets (0-based; e.g. 6 for joint 7).
    pub target: usize,
    /// The side condition.
    pub condition: SideCondition,
}

/// The roles of one expansion.
#[derive(Clone, Debug, PartialEq)]
pub struct Roles {
    /// Role of each loop joint.
    pub joints: [Role; N],
    /// The virtual displacements, one per guiding coefficient.
    pub virtuals: Vec<VirtualDisplacement>,
}

impl Roles {
    /// Roles with the given passive joints (0-based), every other joint locked.
    pub fn with_passive(passive: &[usize]) -> Self {
        let mut joints = [Role::LOCKED; N];
        for &j in passive {
            joints[j] = Role::Passive;
        }
        Roles {
            joints,
            virtuals: Vec::new(),
        }
    }

    /// Sets one joint's role.
    pub fn set(mut self, joint: usize, role: Role) -> Self {
        self.joints[joint] = role;
        self
    }

    fn guided_count(&self) -> usize {
        self.joints
            .iter()
            .filter(|r| matches!(r, Role::Guided(_)))
            .count()
    }
}

/// The coefficients of one expansion.
#[derive(Clone, Debug)]
pub struct Expansion {
    /// The order `p` (angles to `tᵖ`).
    pub order: usize,
    /// Rate coefficients `C[j][k]`, `k < p`.
    pub c: [[f64; K]; N],
    /// The virtual displacements' rates at the start of the step, `C_V[r][j][0]` (their higher
    /// coefficients and the guiding coefficients `γ[r][k]` live only while expanding: every
    /// step is expanded anew, and the expansion is moved and kept by the hundred).
    pub cv0: [[f64; N]; MAX_GUIDED],
    /// Number of virtual displacements.
    pub virtual_count: usize,
}

impl Expansion {
    /// The joint angles after a step `h`: `θⱼ(h) = θⱼ + Σ Cⱼ[k] h^{k+1}/(k+1)` (rad).
    pub fn angles_at(&self, start: &LoopPosture, h: f64) -> LoopPosture {
        std::array::from_fn(|j| start[j] + self.displacement(j, h))
    }

    /// The displacement of joint `j` over a step `h` (rad).
    pub fn displacement(&self, j: usize, h: f64) -> f64 {
        let mut s = 0.0;
        for k in (0..self.order).rev() {
            s = s * h + angle_term(self.c[j][k], k);
        }
        s * h
    }

    /// The angle polynomials' coefficients formed once, for evaluating many points of this
    /// step (the trajectory's samples) without a division per term and point.
    pub fn angle_polynomials(&self) -> AnglePolynomials {
        AnglePolynomials {
            a: std::array::from_fn(|j| {
                std::array::from_fn(|k| {
                    if k < self.order {
                        angle_term(self.c[j][k], k)
                    } else {
                        0.0
                    }
                })
            }),
            order: self.order,
        }
    }

    /// The rate of joint `j` at `h` (rad per unit of the path parameter).
    pub fn rate(&self, j: usize, h: f64) -> f64 {
        horner(&self.c[j][..self.order], h)
    }

    /// The `d`-th derivative of joint `j`'s angle as a power series in `t`: coefficients of
    /// `θ⁽ᵈ⁾(t)` for `d = 0` (angle change, zero constant term), 1 (rate), 2 (rate derivative).
    pub fn angle_derivative_series(&self, j: usize, d: usize, out: &mut [f64]) -> usize {
        let p = self.order;
        match d {
            0 => {
                out[0] = 0.0;
                for k in 0..p {
                    out[k + 1] = self.c[j][k] / (k + 1) as f64;
                }
                p + 1
            }
            1 => {
                out[..p].copy_from_slice(&self.c[j][..p]);
                p
            }
            _ => {
                for k in 1..p {
                    out[k - 1] = self.c[j][k] * k as f64;
                }
                p - 1
            }
        }
    }
}

/// The coefficient of `t^(k+1)` in an angle from the rate coefficient `c = C[k]`: `C[k]/(k+1)`
/// (Eq. (A1) integrated), one expression for [`Expansion::displacement`] and
/// [`AnglePolynomials`], which therefore agree bit for bit.
#[inline]
fn angle_term(c: f64, k: usize) -> f64 {
    c / (k + 1) as f64
}

/// The joint-angle polynomials of one [`Expansion`], `θⱼ(h) = θⱼ + Σ Aⱼ[k] h^{k+1}` with
/// `Aⱼ[k] = Cⱼ[k]/(k+1)` (rad): [`Expansion::angles_at`] with the divisions made once.
#[derive(Clone, Debug)]
pub struct AnglePolynomials {
    a: [[f64; K]; N],
    order: usize,
}

impl AnglePolynomials {
    /// The joint angles after a step `h` from `start` (rad): equal, bit for bit, to
    /// [`Expansion::angles_at`] of the expansion they came from.
    pub fn angles_at(&self, start: &LoopPosture, h: f64) -> LoopPosture {
        std::array::from_fn(|j| {
            let mut s = 0.0;
            for k in (0..self.order).rev() {
                s = s * h + self.a[j][k];
            }
            start[j] + s * h
        })
    }
}

/// Evaluates `Σ c[k] xᵏ`.
pub(crate) fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// The inverse of the passive joints' 6×6 screw matrix, from an LU factorisation with partial
/// pivoting checked for singularity. Hand-written on plain arrays: it is applied once per
/// series order and virtual displacement, the innermost linear algebra of every step, and as
/// an inverse each application is six independent dot products instead of serial
/// substitutions.
#[derive(Clone)]
struct PassiveSolver {
    /// `A⁻¹`: row `i` gives passive joint `index[i]`.
    inverse: [[f64; 6]; 6],
    index: [usize; 6],
}

/// Relative pivot below which a passive set is singular.
const PIVOT_TOLERANCE: f64 = 1e-10;

impl PassiveSolver {
    fn new(
        t0: &[Screw; N],
        passive: &[bool; N],
        theta9: Theta9Display,
    ) -> Result<Self, SeriesError> {
        let mut index = [0; 6];
        let mut n = 0;
        for (j, &p) in passive.iter().enumerate() {
            if p {
                if n == 6 {
                    return Err(SeriesError::PassiveCount {
                        count: passive.iter().filter(|&&p| p).count(),
                    });
                }
                index[n] = j;
                n += 1;
            }
        }
        if n != 6 {
            return Err(SeriesError::PassiveCount { count: n });
        }
        // a[r][c]: component r of passive joint c's screw
        let mut a = [[0.0; 6]; 6];
        for (c, &j) in index.iter().enumerate() {
            let s = &t0[j];
            let col = [s.w.x, s.w.y, s.w.z, s.v.x, s.v.y, s.v.z];
            for r in 0..6 {
                a[r][c] = col[r];
            }
        }
        let scale = a
            .iter()
            .flatten()
            .fold(0.0_f64, |m, x| m.max(x.abs()))
            .max(DIVISOR_FLOOR);
        let mut perm = [0, 1, 2, 3, 4, 5];
        let mut smallest = f64::INFINITY;
        for i in 0..6 {
            // partial pivoting: the largest remaining entry of column i
            let mut p = i;
            for r in i + 1..6 {
                if a[r][i].abs() > a[p][i].abs() {
                    p = r;
                }
            }
            if p != i {
                a.swap(p, i);
                perm.swap(p, i);
            }
            let d = a[i][i];
            smallest = smallest.min(d.abs());
            if d == 0.0 || !d.is_finite() {
                smallest = if d.is_nan() { f64::NAN } else { 0.0 };
                break;
            }
            for r in i + 1..6 {
                let l = a[r][i] / d;
                a[r][i] = l;
                for c in i + 1..6 {
                    a[r][c] -= l * a[i][c];
                }
            }
        }
        let pivot = smallest / scale;
        if pivot.is_nan() || pivot <= PIVOT_TOLERANCE {
            return Err(SeriesError::SingularPassive {
                joints: JointSet(index),
                pivot,
                theta9,
            });
        }
        let mut inverse = [[0.0; 6]; 6];
        for c in 0..6 {
            let mut e = [0.0; 6];
            e[c] = 1.0;
            let x = lu_solve(&a, &perm, &e);
            for r in 0..6 {
                inverse[r][c] = x[r];
            }
        }
        Ok(PassiveSolver { inverse, index })
    }

    /// The passive rates `x` with `Σ xᵢ T_pᵢ = −rhs`, scattered into a 9-vector.
    #[inline]
    fn solve_into(&self, rhs: &Screw, out: &mut [f64; N]) {
        let b = [rhs.w.x, rhs.w.y, rhs.w.z, rhs.v.x, rhs.v.y, rhs.v.z];
        for (i, &j) in self.index.iter().enumerate() {
            let row = &self.inverse[i];
            let mut s = 0.0;
            for c in 0..6 {
                s += row[c] * b[c];
            }
            out[j] = -s;
        }
    }
}

/// `x` with `A x = b` from the LU factors of the row-permuted `A` (`U` on and above the
/// diagonal, the multipliers of the unit-diagonal `L` below; row `i` of the permuted matrix is
/// row `perm[i]` of `A`).
fn lu_solve(lu: &[[f64; 6]; 6], perm: &[usize; 6], b: &[f64; 6]) -> [f64; 6] {
    let mut x = [0.0; 6];
    for i in 0..6 {
        x[i] = b[perm[i]];
    }
    // L y = P b (unit lower), then U x = y
    for i in 1..6 {
        let mut s = x[i];
        for c in 0..i {
            s -= lu[i][c] * x[c];
        }
        x[i] = s;
    }
    for i in (0..6).rev() {
        let mut s = x[i];
        for c in i + 1..6 {
            s -= lu[i][c] * x[c];
        }
        x[i] = s / lu[i][i];
    }
    x
}

/// Everything the expansion needs about the loop at the start of the step.
#[derive(Clone, Copy, Debug)]
pub struct StepStart {
    /// The nine joint screws at `t = 0`.
    pub screws: [Screw; N],
    /// Joint 6p's screw at `t = 0` (used only by virtual displacements driven by 6p).
    pub screw_6p: Screw,
    /// The closure residual ε: the twist from the chain frame to the desired frame (m, rad).
    pub residual: Screw,
    /// The step length the residual is planned to be removed over (in the path parameter);
    /// `≤ 0`: no correction.
    pub h_plan: f64,
    /// θ9 at the start, for messages.
    pub theta9: Theta9Display,
}

impl StepStart {
    /// The same start with the residual removed over `h_plan` instead (the loop's geometry
    /// does not depend on the plan, so a step re-planned at another length reuses it).
    pub fn planned_over(self, h_plan: f64) -> StepStart {
        StepStart { h_plan, ..self }
    }

    /// The residual fed back as `T_BC[0]` (Eq. (A4)): `−ε / h_plan`, removing it over the
    /// planned step; zero for an exact loop or without a plan.
    pub fn t_bc0(&self) -> Screw {
        if self.h_plan > 0.0 {
            self.residual * (-1.0 / self.h_plan)
        } else {
            Screw::ZERO
        }
    }
}

/// Whether joint `i` (0-based) is fixed to ground at either end of the loop (joints 1 and 9):
/// its screw does not move.
fn grounded(i: usize) -> bool {
    i == J1 || i == J9
}

/// Expands the loop to order `p` (Eqs. (A1)-(A12)).
pub fn expand(start: &StepStart, roles: &Roles, order: usize) -> Result<Expansion, SeriesError> {
    if order == 0 || order > MAX_ORDER {
        return Err(SeriesError::OrderOutOfRange {
            order,
            max: MAX_ORDER,
        });
    }
    let nu = roles.guided_count();
    if nu != roles.virtuals.len() || nu > MAX_GUIDED {
        return Err(SeriesError::GuidedMismatch {
            guided: nu,
            virtuals: roles.virtuals.len(),
            max: MAX_GUIDED,
        });
    }
    // the screw and twist series are needed only while expanding: sized to the order, so that
    // an order-10 expansion clears and touches 12 coefficients a series, not the 26 of order 24
    // and the guided state (virtual rates, Eqs. (A7)-(A12)) sized to none when no joint is
    // guided, so that an actual-path step does not clear it either
    match (order, nu) {
        (0..=10, 0) => expand_to::<12, 0>(start, roles, order, nu),
        (0..=10, _) => expand_to::<12, MAX_GUIDED>(start, roles, order, nu),
        (11..=16, 0) => expand_to::<18, 0>(start, roles, order, nu),
        (11..=16, _) => expand_to::<18, MAX_GUIDED>(start, roles, order, nu),
        (_, 0) => expand_to::<K, 0>(start, roles, order, nu),
        _ => expand_to::<K, MAX_GUIDED>(start, roles, order, nu),
    }
}

/// [`expand`] with the screw series held to `KK > order + 1` coefficients and room for
/// `G ≥ nu` guiding coefficients.
fn expand_to<const KK: usize, const G: usize>(
    start: &StepStart,
    roles: &Roles,
    order: usize,
    nu: usize,
) -> Result<Expansion, SeriesError> {
    let t0 = start.screws;
    let passive: [bool; N] = std::array::from_fn(|j| roles.joints[j] == Role::Passive);
    let solver = PassiveSolver::new(&t0, &passive, start.theta9)?;
    // joint 6p's series is carried only when a virtual displacement is driven by it
    let uses_6p = roles
        .virtuals
        .iter()
        .any(|vd| vd.driver == VirtualDriver::Joint6p);

    let mut e = Expansion {
        order,
        c: [[0.0; K]; N],
        cv0: [[0.0; N]; MAX_GUIDED],
        virtual_count: nu,
    };
    // virtual displacement rate coefficients C_V[r][j][k], k ≤ p
    let mut cv = [[[0.0; KK]; N]; G];
    // the screw series T[j][k], k ≤ p: needed only while expanding
    // (joints 1 and 9 are grounded: their screws keep T[0], every higher term is zero)
    let mut t = [[Screw::ZERO; KK]; N];
    for j in 0..N {
        t[j][0] = t0[j];
    }
    let mut t6p = [Screw::ZERO; KK];
    t6p[0] = start.screw_6p;
    // link twists T_C[i][k] of the link before joint i (i = 0..N-1)
    let mut tc = [[Screw::ZERO; KK]; N];

    // --- constants of the guided displacement, once per expansion (A7, A8, A9, A12)
    let mut c_gamma = [[0.0; G]; N];
    let mut t_gamma_c = [[Screw::ZERO; G]; N + 1];
    let mut t_gamma = [[Screw::ZERO; G]; N];
    let mut t_gamma_6p = [Screw::ZERO; G];
    let mut c_gamma_v = [[[0.0; G]; N]; G];
    let mut v_solvers: Vec<PassiveSolver> = Vec::with_capacity(nu);
    let mut guided_joint = [usize::MAX; G];
    if nu > 0 {
        for (j, role) in roles.joints.iter().enumerate() {
            if let Role::Guided(r) = *role {
                if r >= nu || guided_joint[r] != usize::MAX {
                    return Err(SeriesError::GuideAssignment { coefficient: r });
                }
                guided_joint[r] = j;
            }
        }
        for r in 0..nu {
            let g = guided_joint[r];
            let mut col = [0.0; N];
            solver.solve_into(&t0[g], &mut col);
            col[g] = 1.0;
            for j in 0..N {
                c_gamma[j][r] = col[j];
            }
            let mut acc = Screw::ZERO;
            for i in 0..=N {
                t_gamma_c[i][r] = acc;
                if i < N {
                    acc += t0[i] * col[i];
                }
            }
            for i in 0..N {
                if !grounded(i) {
                    t_gamma[i][r] = t_gamma_c[i][r].lie(&t0[i]);
                }
            }
            // 6p is carried by the link after joint 6 (the link before joint 7)
            t_gamma_6p[r] = t_gamma_c[J7][r].lie(&start.screw_6p);
        }
        for (v, vd) in roles.virtuals.iter().enumerate() {
            // the same passive set factorises the same matrix: the least-maximum search's three
            // virtual displacements share the expansion's own passive joints
            let s = if vd.passive == passive {
                solver.clone()
            } else {
                PassiveSolver::new(&t0, &vd.passive, start.theta9)?
            };
            // C_V[0]: unit rate of the driver, locked others, passive solved
            let drive = match vd.driver {
                VirtualDriver::Joint(d) => t0[d],
                VirtualDriver::Joint6p => start.screw_6p,
            };
            let mut cv0 = [0.0; N];
            s.solve_into(&drive, &mut cv0);
            if let VirtualDriver::Joint(d) = vd.driver {
                cv0[d] = 1.0;
            }
            for j in 0..N {
                cv[v][j][0] = cv0[j];
                e.cv0[v][j] = cv0[j];
            }
            // C_γV (A12): A C_γV + Σ C_Vi[0] T_γi = 0
            for r in 0..nu {
                let mut rhs = Screw::ZERO;
                for i in 0..N {
                    rhs += t_gamma[i][r] * cv0[i];
                }
                if vd.driver == VirtualDriver::Joint6p {
                    rhs += t_gamma_6p[r];
                }
                let mut col = [0.0; N];
                s.solve_into(&rhs, &mut col);
                for j in 0..N {
                    c_gamma_v[v][j][r] = if vd.passive[j] { col[j] } else { 0.0 };
                }
            }
            v_solvers.push(s);
        }
    }

    // the joints whose rates a virtual displacement can move (passive or its driver): the
    // others are locked in it, with zero virtual rates throughout
    let mut v_moving = [[false; N]; G];
    for (v, vd) in roles.virtuals.iter().enumerate() {
        v_moving[v] = vd.passive;
        if let VirtualDriver::Joint(d) = vd.driver {
            v_moving[v][d] = true;
        }
    }
    // the joints whose screw series is needed beyond T[0]: a screw enters the expansion only
    // multiplied by its joint's rates, actual or virtual, so a grounded joint (constant screw)
    // or a joint locked in the step and in every virtual displacement (all its rates zero:
    // θ7 and θ8 on the actual path) carries none, and its terms are left zero
    let carried: [bool; N] = std::array::from_fn(|j| {
        !grounded(j) && (roles.joints[j] != Role::LOCKED || v_moving[..nu].iter().any(|m| m[j]))
    });

    for k in 0..order {
        // the known part of each joint's term k of Cⱼ Tⱼ, Σ_{m<k} Tⱼ[k−m] Cⱼ[m] (zero for the
        // grounded joints), shared by (A3)-(A4) and the link twists (A8)
        let mut conv = [Screw::ZERO; N];
        if k > 0 {
            for j in 0..N {
                if !carried[j] {
                    continue;
                }
                let mut s = t[j][k] * e.c[j][0];
                for m in 1..k {
                    s += t[j][k - m] * e.c[j][m];
                }
                conv[j] = s;
            }
        }
        // (A3), (A4): T_BC of the closing link, from coefficients already known
        let mut t_bc = if k == 0 { start.t_bc0() } else { Screw::ZERO };
        for j in 0..N {
            t_bc += conv[j];
        }
        // baseline rates C_β[k] (A7)
        let mut rhs = t_bc;
        let mut c_beta = [0.0; N];
        for (j, role) in roles.joints.iter().enumerate() {
            if let Role::Active(a) = role {
                let ak = if k < 3 { a[k] } else { 0.0 };
                c_beta[j] = ak;
                rhs += t0[j] * ak;
            }
        }
        let mut solved = [0.0; N];
        solver.solve_into(&rhs, &mut solved);
        for j in 0..N {
            if passive[j] {
                c_beta[j] = solved[j];
            }
        }
        // baseline link twists T_βC[i][k] (A8) and screws T_β[i][k+1] (A9)
        let mut acc = Screw::ZERO;
        let mut t_beta_c = [Screw::ZERO; N];
        for i in 0..N {
            t_beta_c[i] = acc;
            acc += t0[i] * c_beta[i] + conv[i];
        }
        let inv = 1.0 / (k + 1) as f64;
        let mut t_beta_next = [Screw::ZERO; N];
        for i in 0..N {
            if !carried[i] {
                continue;
            }
            let mut s = t_beta_c[i].lie(&t0[i]);
            for m in 0..k {
                s += tc[i][m].lie(&t[i][k - m]);
            }
            t_beta_next[i] = s * inv;
        }
        let mut t6p_beta_next = Screw::ZERO;
        if uses_6p {
            t6p_beta_next = t_beta_c[J7].lie(&t6p[0]);
            for m in 0..k {
                t6p_beta_next += tc[J7][m].lie(&t6p[k - m]);
            }
            t6p_beta_next = t6p_beta_next * inv;
        }

        // guiding coefficients γ[k] from the side conditions (A10)-(A12)
        let mut gamma = [0.0; MAX_GUIDED];
        if nu > 0 {
            let mut cbv = [[0.0; N]; MAX_GUIDED];
            let mut mat = Matrix3::<f64>::identity();
            let mut b = Vector3::<f64>::zeros();
            for (v, vd) in roles.virtuals.iter().enumerate() {
                // Σ_i Σ_{m=0..k} C_Vi[m] T̃_i[k+1-m], with T̃_i[k+1] = T_βi[k+1]
                let mut rhs = Screw::ZERO;
                for i in 0..N {
                    if grounded(i) || !v_moving[v][i] {
                        continue;
                    }
                    rhs += t_beta_next[i] * cv[v][i][0];
                    for m in 1..=k {
                        rhs += t[i][k + 1 - m] * cv[v][i][m];
                    }
                }
                if vd.driver == VirtualDriver::Joint6p {
                    rhs += t6p_beta_next;
                }
                let mut col = [0.0; N];
                v_solvers[v].solve_into(&rhs, &mut col);
                for j in 0..N {
                    cbv[v][j] = if vd.passive[j] { col[j] } else { 0.0 };
                }
                let z = vd.target;
                let target = match vd.condition {
                    SideCondition::Hold => 0.0,
                    SideCondition::Restore { over } => {
                        if k == 0 {
                            -cv[v][z][0] / over
                        } else {
                            0.0
                        }
                    }
                };
                for r in 0..nu {
                    mat[(v, r)] = c_gamma_v[v][z][r] * inv;
                }
                b[v] = target - cbv[v][z];
            }
            let sub = mat.fixed_view::<3, 3>(0, 0).into_owned();
            let solved = solve_small(&sub, &b, nu).ok_or(SeriesError::SingularGuide {
                theta9: start.theta9,
            })?;
            gamma[..nu].copy_from_slice(&solved[..nu]);
            for v in 0..nu {
                for j in 0..N {
                    let mut g = 0.0;
                    for r in 0..nu {
                        g += c_gamma_v[v][j][r] * gamma[r];
                    }
                    cv[v][j][k + 1] = cbv[v][j] + g * inv;
                }
            }
        }
        // the actual coefficients (A6), (A8), (A9)
        for j in 0..N {
            let mut g = 0.0;
            for r in 0..nu {
                g += c_gamma[j][r] * gamma[r];
            }
            e.c[j][k] = c_beta[j] + g;
        }
        for i in 0..N {
            let mut s = t_beta_c[i];
            for r in 0..nu {
                s += t_gamma_c[i][r] * gamma[r];
            }
            tc[i][k] = s;
        }
        for i in 0..N {
            if !carried[i] {
                continue;
            }
            let mut s = t_beta_next[i];
            for r in 0..nu {
                s += t_gamma[i][r] * (gamma[r] * inv);
            }
            t[i][k + 1] = s;
        }
        if uses_6p {
            let mut s = t6p_beta_next;
            for r in 0..nu {
                s += t_gamma_6p[r] * (gamma[r] * inv);
            }
            t6p[k + 1] = s;
        }
    }
    Ok(e)
}

/// Solves the leading `n × n` block of `m x = b` (n ≤ 3).
fn solve_small(m: &Matrix3<f64>, b: &Vector3<f64>, n: usize) -> Option<[f64; 3]> {
    let mut out = [0.0; 3];
    match n {
        0 => Some(out),
        1 => {
            if m[(0, 0)].abs() < SINGLE_GUIDE_ZERO {
                return None;
            }
            out[0] = b[0] / m[(0, 0)];
            Some(out)
        }
        2 => {
            let mm = m.fixed_view::<2, 2>(0, 0).into_owned();
            let x = mm.lu().solve(&b.fixed_rows::<2>(0).into_owned())?;
            out[0] = x[0];
            out[1] = x[1];
            Some(out)
        }
        _ => {
            let x = m.lu().solve(b)?;
            out.copy_from_slice(x.as_slice());
            Some(out)
        }
    }
}
