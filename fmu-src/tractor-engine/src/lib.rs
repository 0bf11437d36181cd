//! TractorEngine: the vertical vibration of an MTZ-82 tractor with a D-243 engine on
//! elastic-damping supports, as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`interface`]: value references, variables, units — the FMU's interface;
//! - [`mechanics`]: the equations of motion;
//! - this file: the [`Model`] implementation that joins them to the runtime.
//!
//! The FMU binary is the crate in `fmu/`, which only exports this model through the runtime's
//! C ABI; tools and tests link this crate, so that several models can share one program.
//!
//! The state vector is `(y_c, φ, y_d, ẏ_c, φ̇, ẏ_d, θ)`. With a linear support (`c_d3 = 0`)
//! the model offers the runtime its [`LinearForm`], so steps are integrated exactly; with a
//! non-linear one the runtime's Dormand–Prince integrator takes over. The directional
//! derivatives of every calculated variable with respect to the state and the inputs are exact
//! ([`mechanics::Tractor::tangent`]).

pub mod interface;
pub mod mechanics;

/// Introduction of the FMU's `documentation/index.html` (an HTML fragment).
pub const DOCUMENTATION_HTML: &str = include_str!("documentation.html");

use fmu_runtime::{Harmonic, LinearForm, Model, ModelInfo, Store};
use nalgebra::Vector3;


use interface::vr;
use mechanics::{InputChange, Tractor};

/// The TractorEngine model. It needs no resources; it keeps a memo of the quantities its
/// parameters give ([`mechanics::FrameMemo`]), nothing of an instance's state.
#[derive(Debug, Clone, Default)]
pub struct TractorEngine {
    frame: mechanics::FrameMemo,
}

fn coordinates(x: &[f64]) -> (Vector3<f64>, Vector3<f64>, f64) {
    let x: &[f64; 7] = x.try_into().expect("TractorEngine has seven states");
    (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]), x[6])
}

impl TractorEngine {
    /// The periodic steady state at the crank angle `x[6]`. With a non-linear support
    /// (`c_d3 > 0`) it is refused: a hardening support can have several coexisting periodic
    /// motions near resonance (the jump of a Duffing oscillator), so there is no one steady
    /// state to start from, and which one a run from rest reaches depends on its history.
    fn steady_state(&self, s: &Store, x: &mut [f64]) -> Result<(), String> {
        let mut form = LinearForm::zeros(x.len());
        if !self.linear_form(s, &mut form) {
            return Err(format!(
                "start_steady = true needs a linear support: with c_d3 = {} N/m3 the periodic motion is not unique; set c_d3 = 0 or start from rest",
                s.reals[vr::C_D3 as usize]));
        }
        fmu_runtime::solver::steady::periodic_steady_state(&form, x).map_err(|why| format!("start_steady = true: {why}"))
    }
}

impl Model for TractorEngine {
    fn instantiate(_resources: Option<&std::path::Path>) -> Result<Self, String> {
        Ok(TractorEngine::default())
    }

    fn info(&self) -> &'static ModelInfo {
        &interface::INFO
    }

    /// Each parameter and input alone: exactly its declared range (`interface::VARIABLES`; a
    /// property test holds the two together). Across variables: `m_d < m_tr`, `m1 < m_tr`, and a
    /// positive-definite mass matrix (`J0 > m_f·x_f²`).
    fn check(&self, s: &Store) -> Result<(), String> {
        let reals: &[f64; vr::REAL_COUNT] = s.reals.as_slice().try_into().expect("the store holds TractorEngine's Reals");
        let r = |v: u32| reals[v as usize];
        let positive = [
            ("m_tr", vr::M_TR), ("m_d", vr::M_D), ("L", vr::L), ("m1", vr::M1), ("J0", vr::J0),
            ("c1", vr::C1), ("c2", vr::C2), ("c_d", vr::C_D),
        ];
        for (name, v) in positive {
            if r(v).is_nan() || r(v) < interface::POSITIVE {
                return Err(format!("{name} = {} must be positive (at least {:e})", r(v), interface::POSITIVE));
            }
        }
        for (name, v) in [("l_g", vr::L_G), ("l_s", vr::L_S)] {
            if r(v).is_nan() || r(v) < interface::MIN_LEVER_ARM {
                return Err(format!("{name} = {} m must be at least {} m: a lever arm about the hinge", r(v), interface::MIN_LEVER_ARM));
            }
        }
        let non_negative = [
            ("alpha1", vr::ALPHA1), ("alpha2", vr::ALPHA2), ("alpha_d", vr::ALPHA_D),
            ("U", vr::U), ("c_d3", vr::C_D3), ("omega", vr::OMEGA), ("h", vr::H),
        ];
        for (name, v) in non_negative {
            if r(v).is_nan() || r(v) < 0.0 {
                return Err(format!("{name} = {} must not be negative", r(v)));
            }
        }
        if r(vr::M_D) >= r(vr::M_TR) {
            return Err(format!("m_d = {} kg must be less than the tractor's mass m_tr = {} kg", r(vr::M_D), r(vr::M_TR)));
        }
        if r(vr::M1) >= r(vr::M_TR) {
            return Err(format!("m1 = {} kg must be less than the tractor's mass m_tr = {} kg", r(vr::M1), r(vr::M_TR)));
        }
        let ((m_f, x_f), j0) = (Tractor::frame(s), r(vr::J0));
        let schur = mechanics::schur_complement(m_f, x_f, j0);
        if schur <= 0.0 || schur.is_nan() {
            return Err(format!(
                "J0 = {j0} kg.m2 is too small: the frame's mass {m_f} kg sits {} m from the centre of mass, so J0 must exceed {} kg.m2",
                -x_f, m_f * x_f * x_f));
        }
        Ok(())
    }

    /// At rest in the static equilibrium, with the crank at `theta_0`; with `start_steady`, on
    /// the periodic steady state of the initial inputs at that crank angle (linear support
    /// only, see [`fmu_runtime::solver::steady`]).
    fn initial_state(&self, s: &Store, x: &mut [f64]) -> Result<(), String> {
        let q = Tractor::from_store(s).static_equilibrium();
        x[..3].copy_from_slice(q.as_slice());
        x[3..6].fill(0.0);
        x[6] = s.reals[vr::THETA_0 as usize];
        if s.booleans[vr::START_STEADY as usize] {
            self.steady_state(s, x)?;
        }
        Ok(())
    }

    fn derivatives(&self, s: &Store, _t: f64, x: &[f64], dx: &mut [f64]) {
        let tractor = Tractor::from_store_with(s, &self.frame);
        let (q, q_dot, theta) = coordinates(x);
        let q_ddot = tractor.accelerations(&q, &q_dot, theta);
        dx[..3].copy_from_slice(q_dot.as_slice());
        dx[3..6].copy_from_slice(q_ddot.as_slice());
        dx[6] = tractor.omega;
    }

    fn calculate_values(&self, s: &mut Store, _t: f64, x: &[f64]) {
        let tractor = Tractor::from_store_with(s, &self.frame);
        let (q, q_dot, theta) = coordinates(x);
        // Through the store's memo: the exact stepper starts the next step from this phase.
        let imbalance = tractor.imbalance_amplitude() * s.sin_cos(tractor.order * theta).0;
        let (q_ddot, support_force, support_deflection) = tractor.accelerations_and_support_force(&q, &q_dot, imbalance);
        let dx = [q_dot[0], q_dot[1], q_dot[2], q_ddot[0], q_ddot[1], q_ddot[2], tractor.omega];
        let r: &mut [f64; vr::REAL_COUNT] = s.reals.as_mut_slice().try_into().expect("the store holds TractorEngine's Reals");
        for (&state, &value) in interface::STATES.iter().zip(x) {
            r[state as usize] = value;
        }
        let derivatives = [vr::DER_Y_C, vr::DER_PHI, vr::DER_Y_D, vr::DER_Y_C_DOT, vr::DER_PHI_DOT, vr::DER_Y_D_DOT, vr::DER_THETA];
        for (&der, &value) in derivatives.iter().zip(&dx) {
            r[der as usize] = value;
        }
        r[vr::Y1 as usize] = q[0] + tractor.b * q[1];
        r[vr::Y2 as usize] = q[0] - tractor.a * q[1];
        r[vr::Y1_DOT as usize] = q_dot[0] + tractor.b * q_dot[1];
        r[vr::Y2_DOT as usize] = q_dot[0] - tractor.a * q_dot[1];
        r[vr::F_D as usize] = support_force;
        r[vr::F_U as usize] = imbalance;
        r[vr::DELTA as usize] = support_deflection;
        r[vr::M2 as usize] = tractor.m_f + tractor.m_d - r[vr::M1 as usize];
        r[vr::A as usize] = tractor.a;
        r[vr::B as usize] = tractor.b;
        r[vr::M_F as usize] = tractor.m_f;
    }

    /// Exact forward-mode derivative for changes of the state and the inputs. A change of a
    /// parameter is declined (the runtime then differentiates numerically).
    fn directional_derivative(&self, s: &Store, _t: f64, x: &[f64], dx: &[f64], d_reals: &[f64], d_out: &mut [f64]) -> bool {
        let inputs = [vr::OMEGA, vr::C_D, vr::ALPHA_D, vr::M_RES, vr::Z1, vr::Z2];
        let parameter_changed = d_reals.iter().enumerate().any(|(i, &d)| d != 0.0 && !inputs.contains(&(i as u32)));
        if parameter_changed {
            return false;
        }
        let tractor = Tractor::from_store(s);
        let d = |v: u32| d_reals[v as usize];
        let du = InputChange { omega: d(vr::OMEGA), c_d: d(vr::C_D), alpha_d: d(vr::ALPHA_D), m_res: d(vr::M_RES), z1: d(vr::Z1), z2: d(vr::Z2) };
        let (q, q_dot, theta) = coordinates(x);
        let (dq, dq_dot, dtheta) = coordinates(dx);
        let (dq_ddot, d_force, d_imbalance) = tractor.tangent((&q, &q_dot, theta), (&dq, &dq_dot, dtheta), &du);
        for (i, &state) in interface::STATES.iter().enumerate() {
            d_out[state as usize] = dx[i];
        }
        let derivatives = [vr::DER_Y_C, vr::DER_PHI, vr::DER_Y_D, vr::DER_Y_C_DOT, vr::DER_PHI_DOT, vr::DER_Y_D_DOT, vr::DER_THETA];
        let d_derivatives = [dq_dot[0], dq_dot[1], dq_dot[2], dq_ddot[0], dq_ddot[1], dq_ddot[2], du.omega];
        for (&der, &value) in derivatives.iter().zip(&d_derivatives) {
            d_out[der as usize] = value;
        }
        d_out[vr::Y1 as usize] = dq[0] + tractor.b * dq[1];
        d_out[vr::Y2 as usize] = dq[0] - tractor.a * dq[1];
        d_out[vr::Y1_DOT as usize] = dq_dot[0] + tractor.b * dq_dot[1];
        d_out[vr::Y2_DOT as usize] = dq_dot[0] - tractor.a * dq_dot[1];
        d_out[vr::F_D as usize] = d_force;
        d_out[vr::F_U as usize] = d_imbalance;
        // δ is linear in q: its change is the deflection of the change.
        d_out[vr::DELTA as usize] = tractor.support_deflection(&dq);
        true
    }

    /// `ẋ = A·x + b + g·sin(kθ)` with `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`. `K` and `C` are sums of
    /// three rank-one terms (`K = c1·e1·e1ᵀ + c2·e2·e2ᵀ + c_d·g·gᵀ`, [`mechanics`]), so
    /// `M⁻¹K = Σ c·(M⁻¹e)·eᵀ` from three solves with the mass matrix by its block structure
    /// ([`Tractor::solve_mass`]), which also give `M⁻¹C`: no matrix is inverted or multiplied.
    fn linear_form(&self, s: &Store, form: &mut LinearForm) -> bool {
        let t = Tractor::from_store(s);
        if t.c_d3 != 0.0 {
            return false;
        }
        // The mass matrix is invertible exactly when its determinant m_d·m_f·(J0 − m_f·x_f²)
        // is not zero (check() requires it positive definite).
        if t.m_d == 0.0 || t.m_f == 0.0 || t.frame_schur_complement() == 0.0 {
            return false;
        }
        let springs = t.springs();
        let solved = [t.solve_mass(&springs[0].0), t.solve_mass(&springs[1].0), t.solve_mass(&springs[2].0)];
        let a = form.a.as_mut_slice(); // 7×7, column-major
        a.fill(0.0);
        for i in 0..3 {
            a[(i + 3) * 7 + i] = 1.0; // d/dt q = q̇
            for j in 0..3 {
                let (mut stiffness, mut damping) = (0.0, 0.0);
                for (&(e, c, alpha), u) in springs.iter().zip(&solved) {
                    let ue = u[i] * e[j];
                    stiffness += c * ue;
                    damping += alpha * ue;
                }
                a[j * 7 + 3 + i] = -stiffness;
                a[(3 + j) * 7 + 3 + i] = -damping;
            }
        }
        form.b.fill(0.0);
        form.b.rows_mut(3, 3).copy_from(&t.solve_mass(&t.static_force()));
        form.b[6] = t.omega;
        let harmonic = form.harmonic.get_or_insert_with(|| Harmonic {
            g: nalgebra::DVector::zeros(7),
            frequency: 0.0,
            phase_state: 6,
            phase_factor: 1.0,
        });
        // M⁻¹·(0, 0, F_u): the power unit's row of the block-diagonal mass matrix alone.
        harmonic.g.fill(0.0);
        harmonic.g[5] = t.imbalance_amplitude() / t.m_d;
        harmonic.frequency = t.order * t.omega;
        harmonic.phase_factor = t.order;
        true
    }
}
