//! The equations of motion of the tractor and its power unit.
//!
//! Planar model with three independent coordinates `q = (y_c, φ, y_d)`, measured from static
//! equilibrium: the frame's vertical displacement at the tractor's centre of mass G, its pitch
//! angle (positive nose-up), and the vertical displacement of the power unit's centre of mass.
//! The power unit is hinged to the frame at the rear and carried by the elastic-damping support
//! at the front, so its only freedom relative to the frame is a rotation about the hinge; the
//! support deflection is `δ = λ·(y_d − y_c − d·φ)` with the lever ratio `λ = l_s/l_g`.
//!
//! From the kinetic energy `T = ½·m_f·ẏ_c² + m_f·x_f·ẏ_c·φ̇ + ½·J0·φ̇² + ½·m_d·ẏ_d²`
//! (`x_f = −m_d·d/m_f` is the frame's own centre of mass, so that the whole tractor's is at G),
//! the potential energy `V = ½·c1·(y1 − z1)² + ½·c2·(y2 − z2)² + ½·c_d·δ² + ¼·c_d3·δ⁴` with
//! `y1 = y_c + b·φ`, `y2 = y_c − a·φ`, and the Rayleigh function `D` of the same form in the
//! damping coefficients, Lagrange's equations give
//!
//! `M·q̈ + C·q̇ + K·q = Q(t) − c_d3·δ³·λ·e_d`,
//!
//! `K = c1·e1·e1ᵀ + c2·e2·e2ᵀ + c_d·λ²·e_d·e_dᵀ` (and `C` alike), `e1 = (1, b, 0)`,
//! `e2 = (1, −a, 0)`, `e_d = (−1, −d, 1)`, and the generalized force
//! `Q = c1·z1·e1 + c2·z2·e2 + (0, M_res, U·(kω)²·sin kθ)`. The derivation and every difference
//! from the paper's equations (1)–(4) are in docs/model.md.
//!
//! [`Tractor::tangent`] is the exact first-order change of the accelerations and forces for a
//! change of the state and of the inputs (the mass matrix is constant, so `∂q̈ = M⁻¹·∂r` with
//! `r` the right-hand side above):
//!
//! `∂r = ∂Q + e3·∂F_u − g·(3·c_d3·δ²·∂δ + δ·∂c_d + δ̇·∂α_d) − K·∂q − C·∂q̇`, `g = λ·e_d`,
//! `e3 = (0, 0, 1)`, `∂δ = gᵀ·∂q`, the imbalance force's change
//! `∂F_u = U·k²·(2·ω·sin kθ·∂ω + ω²·k·cos kθ·∂θ)`,
//! `∂Q = c1·∂z1·e1 + c2·∂z2·e2 + (0, ∂M_res, 0)`, and for the support force
//! `∂F_d = (c_d + 3·c_d3·δ²)·∂δ + α_d·∂δ̇ + δ·∂c_d + δ̇·∂α_d`.

use std::cell::Cell;

use nalgebra::{Matrix3, Vector3};

use crate::interface::vr;
use fmu_runtime::Store;

/// `J0 − m_f·x_f²`, computed as the block solve of the mass matrix uses it.
pub fn schur_complement(m_f: f64, x_f: f64, j0: f64) -> f64 {
    j0 - (m_f * x_f) * x_f
}

/// Parameters and inputs of one evaluation, read from the store.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tractor {
    pub m_f: f64,
    pub m_d: f64,
    pub j0: f64,
    /// Position of the frame's own centre of mass ahead of G (negative: behind).
    pub x_f: f64,
    pub a: f64,
    pub b: f64,
    pub d: f64,
    pub c1: f64,
    pub c2: f64,
    pub alpha1: f64,
    pub alpha2: f64,
    pub c_d: f64,
    pub alpha_d: f64,
    pub c_d3: f64,
    /// Lever ratio `l_s / l_g` of the support about the hinge.
    pub lambda: f64,
    pub imbalance: f64,
    pub order: f64,
    pub omega: f64,
    pub m_res: f64,
    pub z1: f64,
    pub z2: f64,
}

/// A change of the inputs, for [`Tractor::tangent`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct InputChange {
    pub omega: f64,
    pub c_d: f64,
    pub alpha_d: f64,
    pub m_res: f64,
    pub z1: f64,
    pub z2: f64,
}

/// The frame's geometry and mass as the parameters `m_tr, m_d, L, m1, d, l_s, l_g` give them:
/// the divisions of [`Tractor::from_store`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Frame {
    m_f: f64,
    a: f64,
    b: f64,
    x_f: f64,
    lambda: f64,
}

/// The parameters a [`Frame`] is derived from.
const FRAME_PARAMETERS: [u32; 7] = [vr::M_TR, vr::M_D, vr::L, vr::M1, vr::D, vr::L_S, vr::L_G];

impl Frame {
    fn of(p: [f64; 7]) -> Frame {
        let [m_tr, m_d, l, m1, d, l_s, l_g] = p;
        let m_f = m_tr - m_d;
        let a = l * m1 / m_tr;
        Frame { m_f, a, b: l - a, x_f: -m_d * d / m_f, lambda: l_s / l_g }
    }
}

/// The last [`Frame`] derived, with the bits of the parameter values it was derived from: a
/// memo for [`Tractor::from_store_with`], so that the evaluations of a run whose frame does not
/// change (every step after the parameters are set) skip its divisions. The values are those
/// [`Tractor::from_store`] computes, whatever was derived before.
#[derive(Debug, Clone, Default)]
pub struct FrameMemo {
    /// The bits of the parameters of `frame`; `None` before the first.
    key: Cell<Option<[u64; 7]>>,
    frame: Cell<Frame>,
}

impl FrameMemo {
    #[inline]
    fn frame(&self, r: &[f64; vr::REAL_COUNT]) -> Frame {
        let p = FRAME_PARAMETERS.map(|v| r[v as usize]);
        let bits = p.map(f64::to_bits);
        // Compared as one OR of differences: no call to `bcmp`.
        let same = |key: [u64; 7]| key.iter().zip(&bits).fold(0, |acc, (k, b)| acc | (k ^ b)) == 0;
        if self.key.get().is_some_and(same) {
            return self.frame.get();
        }
        let frame = Frame::of(p);
        self.key.set(Some(bits));
        self.frame.set(frame);
        frame
    }
}

impl Tractor {
    pub fn from_store(s: &Store) -> Tractor {
        Tractor::from_store_with(s, &FrameMemo::default())
    }

    /// [`Tractor::from_store`], the frame's part through `memo`.
    #[inline]
    pub fn from_store_with(s: &Store, memo: &FrameMemo) -> Tractor {
        let reals: &[f64; vr::REAL_COUNT] = s.reals.as_slice().try_into().expect("the store holds TractorEngine's Reals");
        let r = |v: u32| reals[v as usize];
        let Frame { m_f, a, b, x_f, lambda } = memo.frame(reals);
        Tractor {
            m_f,
            m_d: r(vr::M_D),
            j0: r(vr::J0),
            x_f,
            a,
            b,
            d: r(vr::D),
            c1: r(vr::C1),
            c2: r(vr::C2),
            alpha1: r(vr::ALPHA1),
            alpha2: r(vr::ALPHA2),
            c_d: r(vr::C_D),
            alpha_d: r(vr::ALPHA_D),
            c_d3: r(vr::C_D3),
            lambda,
            imbalance: r(vr::U),
            order: s.integers[vr::K as usize] as f64,
            omega: r(vr::OMEGA),
            m_res: r(vr::M_RES),
            z1: r(vr::Z1),
            z2: r(vr::Z2),
        }
    }

    /// The frame's mass `m_f = m_tr − m_d` and the position `x_f = −m_d·d/m_f` of its centre
    /// of mass, as [`Tractor::from_store`] sets them.
    pub fn frame(s: &Store) -> (f64, f64) {
        let r = |v: u32| s.reals[v as usize];
        let m_f = r(vr::M_TR) - r(vr::M_D);
        (m_f, -r(vr::M_D) * r(vr::D) / m_f)
    }

    fn e1(&self) -> Vector3<f64> {
        Vector3::new(1.0, self.b, 0.0)
    }

    fn e2(&self) -> Vector3<f64> {
        Vector3::new(1.0, -self.a, 0.0)
    }

    /// Gradient of the support deflection `δ` with respect to `q`: `λ·e_d`.
    fn support_gradient(&self) -> Vector3<f64> {
        Vector3::new(-1.0, -self.d, 1.0) * self.lambda
    }

    /// The three springs and dampers as `(e, c, α)`: the front and rear tyres and the support,
    /// each contributing `c·e·eᵀ` to `K` and `α·e·eᵀ` to `C`.
    pub fn springs(&self) -> [(Vector3<f64>, f64, f64); 3] {
        [(self.e1(), self.c1, self.alpha1), (self.e2(), self.c2, self.alpha2), (self.support_gradient(), self.c_d, self.alpha_d)]
    }

    pub fn mass(&self) -> Matrix3<f64> {
        let coupling = self.m_f * self.x_f;
        Matrix3::new(self.m_f, coupling, 0.0, coupling, self.j0, 0.0, 0.0, 0.0, self.m_d)
    }

    /// Stiffness matrix of the linear part of the supports.
    pub fn stiffness(&self) -> Matrix3<f64> {
        let (e1, e2, g) = (self.e1(), self.e2(), self.support_gradient());
        e1 * e1.transpose() * self.c1 + e2 * e2.transpose() * self.c2 + g * g.transpose() * self.c_d
    }

    pub fn damping(&self) -> Matrix3<f64> {
        let (e1, e2, g) = (self.e1(), self.e2(), self.support_gradient());
        e1 * e1.transpose() * self.alpha1 + e2 * e2.transpose() * self.alpha2 + g * g.transpose() * self.alpha_d
    }

    /// Support deflection `δ` for the coordinates `q`.
    pub fn support_deflection(&self, q: &Vector3<f64>) -> f64 {
        self.support_gradient().dot(q)
    }

    /// Amplitude of the imbalance force, `U·(kω)²`.
    pub fn imbalance_amplitude(&self) -> f64 {
        self.imbalance * (self.order * self.omega).powi(2)
    }

    /// The generalized force of the ground inputs and the resistance moment.
    pub fn static_force(&self) -> Vector3<f64> {
        self.e1() * (self.c1 * self.z1) + self.e2() * (self.c2 * self.z2) + Vector3::new(0.0, self.m_res, 0.0)
    }

    /// Force of the power unit's support on the frame, upward: `c_d·δ + α_d·δ̇ + c_d3·δ³`.
    pub fn support_force(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>) -> f64 {
        let delta = self.support_deflection(q);
        let rate = self.support_deflection(q_dot);
        self.c_d * delta + self.alpha_d * rate + self.c_d3 * delta.powi(3)
    }

    /// Generalized accelerations `q̈` at crank angle `theta`.
    pub fn accelerations(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>, theta: f64) -> Vector3<f64> {
        self.accelerations_with_excitation(q, q_dot, self.imbalance_amplitude() * (self.order * theta).sin())
    }

    /// [`Tractor::accelerations`] with the imbalance force `F_u` given. The support, tyre and
    /// damper forces as sums over the three springs and dampers (`e·c·(e·q)`), without forming
    /// the matrices, and the mass matrix solved by its block structure.
    pub fn accelerations_with_excitation(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>, imbalance: f64) -> Vector3<f64> {
        self.accelerations_and_support_force(q, q_dot, imbalance).0
    }

    /// [`Tractor::accelerations_with_excitation`], the [`Tractor::support_force`] it includes
    /// and the [`Tractor::support_deflection`] that force is computed from, each computed once:
    /// `(q̈, F_d, δ)`.
    #[inline]
    ///
    /// Written out per coordinate: the vectors' zero entries (`e₁ = (1, b, 0)`, `e₂ = (1, −a, 0)`,
    /// the loads' third entry) are left out instead of multiplied, which gives the values of the
    /// vector form (the same products and sums in the same order; only the sign of a zero
    /// result can differ) in about half the instructions.
    pub fn accelerations_and_support_force(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>, imbalance: f64) -> (Vector3<f64>, f64, f64) {
        let (a, b) = (self.a, self.b);
        let g = [-self.lambda, -self.d * self.lambda, self.lambda];
        let (delta, rate) = (g[0] * q[0] + g[1] * q[1] + g[2] * q[2], g[0] * q_dot[0] + g[1] * q_dot[1] + g[2] * q_dot[2]);
        let support = self.c_d * delta + self.alpha_d * rate + self.c_d3 * delta.powi(3);
        let front = self.c1 * (q[0] + b * q[1]) + self.alpha1 * (q_dot[0] + b * q_dot[1]);
        let rear = self.c2 * (q[0] + -a * q[1]) + self.alpha2 * (q_dot[0] + -a * q_dot[1]);
        let (tyre1, tyre2) = (self.c1 * self.z1, self.c2 * self.z2);
        let rhs = Vector3::new(
            tyre1 + tyre2 - front - rear - g[0] * support,
            b * tyre1 + -a * tyre2 + self.m_res - b * front - -a * rear - g[1] * support,
            imbalance - g[2] * support,
        );
        (self.solve_mass(&rhs), support, delta)
    }

    /// `J0 − m_f·x_f²` as [`Tractor::solve_mass`] computes it: with `m_f > 0` and `m_d > 0`,
    /// the mass matrix is positive definite exactly when this is positive.
    pub fn frame_schur_complement(&self) -> f64 {
        schur_complement(self.m_f, self.x_f, self.j0)
    }

    /// `M⁻¹·r` for the mass matrix `[[m_f, m_f·x_f, 0], [m_f·x_f, J0, 0], [0, 0, m_d]]`: the
    /// frame's 2×2 block by `LDLᵀ` with `L = [[1, 0], [x_f, 1]]` and `D = diag(m_f, J0 − m_f·x_f²)`
    /// (the Schur complement is positive, checked with the parameters), the power unit alone.
    /// Two divisions depend on each other (`x_f`, then the pitch), the others run beside them.
    pub fn solve_mass(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let phi = (r[1] - self.x_f * r[0]) / self.frame_schur_complement();
        Vector3::new(r[0] / self.m_f - self.x_f * phi, phi, r[2] / self.m_d)
    }

    /// The exact first-order change `(∂q̈, ∂F_d, ∂F_u)` at `(q, q̇, θ)` for a change `(dq, dq̇,
    /// dθ)` of the state and `du` of the inputs (the formulas are in the module documentation).
    pub fn tangent(&self, x: (&Vector3<f64>, &Vector3<f64>, f64), dx: (&Vector3<f64>, &Vector3<f64>, f64), du: &InputChange) -> (Vector3<f64>, f64, f64) {
        let ((q, q_dot, theta), (dq, dq_dot, dtheta)) = (x, dx);
        let g = self.support_gradient();
        let (delta, rate) = (g.dot(q), g.dot(q_dot));
        let (d_delta, d_rate) = (g.dot(dq), g.dot(dq_dot));
        let k_theta = self.order * theta;
        let d_imbalance = self.imbalance
            * self.order
            * self.order
            * (2.0 * self.omega * k_theta.sin() * du.omega + self.omega * self.omega * self.order * k_theta.cos() * dtheta);
        let d_load = self.e1() * (self.c1 * du.z1) + self.e2() * (self.c2 * du.z2) + Vector3::new(0.0, du.m_res, d_imbalance);
        let d_support = 3.0 * self.c_d3 * delta * delta * d_delta + delta * du.c_d + rate * du.alpha_d;
        let d_rhs = d_load - g * d_support - self.stiffness() * dq - self.damping() * dq_dot;
        let d_q_ddot = self.solve_mass(&d_rhs);
        let d_force = (self.c_d + 3.0 * self.c_d3 * delta * delta) * d_delta + self.alpha_d * d_rate + delta * du.c_d + rate * du.alpha_d;
        (d_q_ddot, d_force, d_imbalance)
    }

    /// Static equilibrium under the constant loads, `K·q + c_d3·δ³·λ·e_d = Q_static`, in closed
    /// form. The power unit carries no static load, so the third row is
    /// `λ·(c_d·δ + c_d3·δ³) = 0`, whose only root for `c_d > 0, c_d3 ≥ 0` is `δ = 0`: the support
    /// is undeflected, `y_d = y_c + d·φ`, and the frame rests on its tyres alone. Their balance of
    /// forces and moments gives the axles `y1 = z1 + M_res/(L·c1)`, `y2 = z2 − M_res/(L·c2)`,
    /// then `φ = (y1 − y2)/L` and `y_c = (a·y1 + b·y2)/L`. No matrix is factorized, so a tyre
    /// stiffness many orders of magnitude below the other (inside its declared range) still
    /// has its equilibrium, where a Cholesky factor of `K` would see a singular matrix.
    pub fn static_equilibrium(&self) -> Vector3<f64> {
        let l = self.a + self.b;
        let y1 = self.z1 + self.m_res / (l * self.c1);
        let y2 = self.z2 - self.m_res / (l * self.c2);
        let phi = (y1 - y2) / l;
        let y_c = (self.a * y1 + self.b * y2) / l;
        Vector3::new(y_c, phi, y_c + self.d * phi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form solves `K·q = Q_static` (linear support), and with a cubic term the
    /// full static balance, since the support is undeflected.
    #[test]
    fn the_static_equilibrium_balances_the_static_loads() {
        let mut store = Store::with_start_values(&crate::interface::INFO);
        for (m_res, z1, z2, c_d3) in [(0.0, 0.0, 0.0, 0.0), (2500.0, 0.01, -0.02, 0.0), (-4000.0, -0.03, 0.005, 1e12)] {
            store.reals[vr::M_RES as usize] = m_res;
            store.reals[vr::Z1 as usize] = z1;
            store.reals[vr::Z2 as usize] = z2;
            store.reals[vr::C_D3 as usize] = c_d3;
            let t = Tractor::from_store(&store);
            let q = t.static_equilibrium();
            let delta = t.support_deflection(&q);
            let residual = t.stiffness() * q + t.support_gradient() * (t.c_d3 * delta.powi(3)) - t.static_force();
            let scale = t.static_force().norm().max(t.c1 * 1e-3);
            assert!(residual.norm() <= 1e-12 * scale, "M_res = {m_res}: residual {residual}");
            assert!(delta.abs() <= 1e-15, "δ = {delta}");
        }
    }

    /// The accelerations by springs and dampers and the block solve equal the textbook
    /// `M⁻¹·(f − K·q − C·q̇)` with the matrices formed and a Cholesky solve, to rounding.
    #[test]
    fn accelerations_equal_the_matrix_formula() {
        let mut store = Store::with_start_values(&crate::interface::INFO);
        store.reals[vr::OMEGA as usize] = 180.0;
        store.reals[vr::M_RES as usize] = 2500.0;
        store.reals[vr::Z1 as usize] = 0.01;
        store.reals[vr::C_D3 as usize] = 1e9;
        let t = Tractor::from_store(&store);
        let (q, q_dot, theta) = (Vector3::new(2e-3, -1e-3, 4e-3), Vector3::new(0.05, -0.2, 0.3), 1.1);
        let delta = t.support_deflection(&q);
        let excitation = Vector3::new(0.0, 0.0, t.imbalance_amplitude() * (t.order * theta).sin());
        let rhs = t.static_force() + excitation - t.support_gradient() * (t.c_d3 * delta.powi(3)) - t.stiffness() * q - t.damping() * q_dot;
        let expected = t.mass().cholesky().unwrap().solve(&rhs);
        let got = t.accelerations(&q, &q_dot, theta);
        for i in 0..3 {
            assert!((got[i] - expected[i]).abs() <= 1e-13 * expected.amax(), "{i}: {} vs {}", got[i], expected[i]);
        }
    }

    /// The deflection the written-out evaluation returns (the FMU's `delta`) is the one its
    /// support force is computed from, and equals [`Tractor::support_deflection`]: bitwise,
    /// as the two are the same products and sums in the same order.
    #[test]
    fn the_support_deflection_is_the_one_the_force_uses() {
        let mut store = Store::with_start_values(&crate::interface::INFO);
        store.reals[vr::C_D3 as usize] = 1e12;
        store.reals[vr::L_S as usize] = 0.7;
        store.reals[vr::D as usize] = 0.8;
        let t = Tractor::from_store(&store);
        let (q, q_dot) = (Vector3::new(2e-3, -1e-3, 4e-3), Vector3::new(0.05, -0.2, 0.3));
        let (_, force, delta) = t.accelerations_and_support_force(&q, &q_dot, 123.0);
        assert_eq!(delta.to_bits(), t.support_deflection(&q).to_bits());
        assert_eq!(force.to_bits(), t.support_force(&q, &q_dot).to_bits());
        let lambda = 0.7 / 0.45;
        assert!((delta - lambda * (q[2] - q[0] - 0.8 * q[1])).abs() <= 1e-15, "δ = {delta}");
    }

    /// The linear form (built from three mass solves) against the textbook blocks `−M⁻¹K`,
    /// `−M⁻¹C`, `M⁻¹·Q_static` and `M⁻¹·e3·U(kω)²` with `M⁻¹` the inverse of the formed mass
    /// matrix, to rounding.
    #[test]
    fn the_linear_form_is_the_textbook_one() {
        use fmu_runtime::{LinearForm, Model};
        let mut store = Store::with_start_values(&crate::interface::INFO);
        store.reals[vr::OMEGA as usize] = 180.0;
        store.reals[vr::M_RES as usize] = 2500.0;
        store.reals[vr::Z1 as usize] = 0.01;
        store.reals[vr::Z2 as usize] = -0.004;
        store.reals[vr::C_D as usize] = 2.1e5;
        store.reals[vr::ALPHA_D as usize] = 900.0;
        let t = Tractor::from_store(&store);
        let mut form = LinearForm::zeros(7);
        assert!(crate::TractorEngine::default().linear_form(&store, &mut form));
        let inverse = t.mass().try_inverse().unwrap();
        let (k, c) = (-(inverse * t.stiffness()), -(inverse * t.damping()));
        let close = |got: f64, expected: f64, scale: f64, what: &str| {
            assert!((got - expected).abs() <= 1e-13 * scale, "{what}: {got} vs {expected}");
        };
        for i in 0..3 {
            for j in 0..3 {
                close(form.a[(3 + i, j)], k[(i, j)], k.amax(), "−M⁻¹K");
                close(form.a[(3 + i, 3 + j)], c[(i, j)], c.amax(), "−M⁻¹C");
                assert_eq!(form.a[(i, j)], 0.0);
                assert_eq!(form.a[(i, 3 + j)], if i == j { 1.0 } else { 0.0 });
            }
        }
        let b = inverse * t.static_force();
        let g = inverse * Vector3::new(0.0, 0.0, t.imbalance_amplitude());
        for i in 0..3 {
            close(form.b[3 + i], b[i], b.amax(), "M⁻¹·Q");
            close(form.harmonic.as_ref().unwrap().g[3 + i], g[i], g.amax(), "M⁻¹·e3·F");
        }
        assert_eq!((form.b[6], form.harmonic.as_ref().unwrap().frequency), (t.omega, t.order * t.omega));
        assert!(form.a.row(6).iter().all(|&v| v == 0.0));
    }
}
