//! The linearised model (tyres always in contact): mass, damping and stiffness matrices, the state
//! matrix, its modes, and the largest stable step they set.

use super::law::Law;
use super::layout::{State, I_BOUNCE, I_PITCH, I_ROLL, I_WHEEL, N_DOF, N_MECH};
use super::model::RideModel;
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};

/// A vector over the generalised coordinates `q`.
type Dof = SVector<f64, N_DOF>;
/// A matrix over the generalised coordinates `q` (mass, damping, stiffness).
pub type DofMatrix = SMatrix<f64, N_DOF, N_DOF>;

/// One mode of the linearised model.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// `bounce`, `pitch`, `roll` or `wheel hop`.
    pub kind: &'static str,
    /// Index (0..7) of the generalised coordinate that dominates the mode's kinetic energy.
    pub dominant_dof: usize,
    /// Natural frequency |λ| / 2π, Hz, of the eigenvalue λ = -ζ ω_n ± i ω_n √(1 - ζ²) of the damped
    /// (closed-loop) state matrix: ω_n = |λ|. It is the undamped frequency of a single-DOF oscillator; for
    /// this coupled model with non-proportional damping it is not the frequency of the undamped
    /// system (M, K), only close to it when the damping is light.
    pub natural_hz: f64,
    /// Damped frequency Im(λ) / 2π, Hz.
    pub damped_hz: f64,
    /// Damping ratio -Re(λ) / |λ|.
    pub damping_ratio: f64,
    /// Mode shape (position part, real, normalised so the dominant entry is +1).
    pub shape: [f64; N_DOF],
    /// A mechanical state `[q, q̇]` that excites this mode alone: the real part of the complex eigenvector,
    /// scaled like `shape`. The linear free response from it is `Re(v e^{λt})`.
    pub initial_state: [f64; N_MECH],
}

/// Eigenvalues of a square matrix by the real Schur decomposition, bounded as [`eigenvalues`].
pub(super) fn dyn_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    nalgebra::Schur::try_new(a.clone(), f64::EPSILON, 10_000)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

/// Eigenvalues of `a` by the real Schur decomposition with a bounded number of iterations (None if it
/// does not converge: extreme parameter values must not hang a run).
fn eigenvalues(a: &SMatrix<f64, N_MECH, N_MECH>) -> Option<Vec<Complex<f64>>> {
    nalgebra::Schur::try_new(*a, f64::EPSILON, 10_000)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

impl RideModel {
    /// Mechanical energy of a state relative to static equilibrium on a flat road (kinetic plus spring and
    /// tyre potential, linear tyres), J. With the road at zero and all tyres in contact, the change of this
    /// energy equals actuator work minus damper dissipation.
    pub fn mechanical_energy_j(&self, x: &State) -> f64 {
        let q = x.fixed_rows::<N_DOF>(0).into_owned();
        let v = x.fixed_rows::<N_DOF>(N_DOF).into_owned();
        let (m, _, k) = self.linear_matrices();
        0.5 * (v.transpose() * m * v)[0] + 0.5 * (q.transpose() * k * q)[0]
    }

    /// Corner Jacobian: body-corner height = `J_c · [z, θ, φ]`, as a vector over `q` (zero at the wheels).
    fn jacobian(&self, c: usize) -> Dof {
        let mut j = Dof::zeros();
        j[I_BOUNCE] = 1.0;
        j[I_PITCH] = -self.x_c[c];
        j[I_ROLL] = self.y_c[c];
        j
    }

    /// Mass, damping and stiffness matrices of the linearised model (tyres always in contact, in the
    /// coordinates `q`) with the passive elements only: springs, and the passive dampers, or the
    /// semi-active damper at its hardest setting `c_max` where it replaces them. The actuator enters
    /// through [`RideModel::input_matrix`] and the law's gain ([`RideModel::state_matrix`]).
    pub fn linear_matrices(&self) -> (DofMatrix, DofMatrix, DofMatrix) {
        let mut m = DofMatrix::zeros();
        let mut c = DofMatrix::zeros();
        let mut k = DofMatrix::zeros();
        m[(I_BOUNCE, I_BOUNCE)] = self.m_s;
        m[(I_PITCH, I_PITCH)] = self.i_y;
        m[(I_ROLL, I_ROLL)] = self.i_x;
        let c_semi = match self.act.law {
            Law::SemiActive(ref l) => l.c_max,
            Law::Passive | Law::Velocity(_) | Law::Lqr(_) | Law::StateFeedback(_) => 0.0,
        };
        for (corner, &w) in I_WHEEL.iter().enumerate() {
            m[(w, w)] = self.m_u[corner];
            let b = self.coupling(corner);
            k += b * b.transpose() * self.k_s[corner];
            c += b * b.transpose() * (self.c_s[corner] + c_semi);
            k[(w, w)] += self.k_t[corner];
        }
        (m, c, k)
    }

    /// Suspension element between body corner `c` (`J_c q`) and wheel `c`: the coupling vector
    /// `b = J_c - e_w`; a force `F` up on the body at the corner is the generalised force `b F`.
    fn coupling(&self, corner: usize) -> Dof {
        let mut b = self.jacobian(corner);
        b[I_WHEEL[corner]] = -1.0;
        b
    }

    /// Open-loop state matrix `A` of the linearised model without the actuator: `d[q, q̇]/dt = A [q, q̇]
    /// + B u` ([`RideModel::input_matrix`]).
    pub fn open_loop_state_matrix(&self) -> SMatrix<f64, N_MECH, N_MECH> {
        let (m, c, k) = self.linear_matrices();
        let minv = DofMatrix::from_diagonal(&m.diagonal().map(|v| 1.0 / v));
        let mut a = SMatrix::<f64, N_MECH, N_MECH>::zeros();
        // Positions then velocities: d q / dt = q̇, d q̇ / dt = -M⁻¹ K q - M⁻¹ C q̇.
        a.fixed_view_mut::<N_DOF, N_DOF>(0, N_DOF)
            .copy_from(&DofMatrix::identity());
        a.fixed_view_mut::<N_DOF, N_DOF>(N_DOF, 0)
            .copy_from(&(-minv * k));
        a.fixed_view_mut::<N_DOF, N_DOF>(N_DOF, N_DOF)
            .copy_from(&(-minv * c));
        a
    }

    /// Input matrix `B` (14 × 4): the four actuator forces (up on the body at each corner, N) into the
    /// mechanical state's derivative, `[0; M⁻¹ [b_fl .. b_rr]]`.
    pub fn input_matrix(&self) -> SMatrix<f64, N_MECH, 4> {
        let (m, _, _) = self.linear_matrices();
        let mut b = SMatrix::<f64, N_MECH, 4>::zeros();
        for corner in 0..4 {
            let bc = self.coupling(corner);
            for j in 0..N_DOF {
                b[(N_DOF + j, corner)] = bc[j] / m[(j, j)];
            }
        }
        b
    }

    /// The law's linear gain `G` (4 × 14): the force asked `F = G [q, q̇]` (skyhook, groundhook and hybrid
    /// from the corner velocities, `-K` for the LQR, the file's gain for `state_feedback` (its
    /// tyre-deflection terms on the wheel heights, the road a disturbance at zero); zero for the passive
    /// and semi-active suspension).
    pub fn law_gain(&self) -> SMatrix<f64, 4, N_MECH> {
        let mut g = SMatrix::<f64, 4, N_MECH>::zeros();
        match &self.act.law {
            Law::Velocity(l) => {
                let (a, b) = (l.a, l.b);
                for corner in 0..4 {
                    let s = self.jacobian(corner);
                    for j in 0..N_DOF {
                        g[(corner, N_DOF + j)] = -a * s[j];
                    }
                    g[(corner, N_DOF + I_WHEEL[corner])] += b;
                }
            }
            Law::Lqr(k) => g = -k.k,
            Law::StateFeedback(f) => g = f.state_gain(),
            Law::Passive | Law::SemiActive(_) => {}
        }
        g
    }

    /// State matrix of the linearised closed loop without force limit and lag, `A + B G`:
    /// `d[q, q̇]/dt = (A + B G) [q, q̇]`.
    pub fn state_matrix(&self) -> SMatrix<f64, N_MECH, N_MECH> {
        self.open_loop_state_matrix() + self.input_matrix() * self.law_gain()
    }

    /// The linearised closed loop with the actuator's lag if it has one (then 18 × 18, the four delivered
    /// forces last: `τ Ḟ = G x - F`), else [`RideModel::state_matrix`].
    pub fn closed_loop_matrix(&self) -> DMatrix<f64> {
        if !self.act.lagged {
            let a = self.state_matrix();
            return DMatrix::from_fn(N_MECH, N_MECH, |r, c| a[(r, c)]);
        }
        let (a, b, g) = (
            self.open_loop_state_matrix(),
            self.input_matrix(),
            self.law_gain(),
        );
        let n = N_MECH + 4;
        let it = self.act.inv_tau_per_s;
        DMatrix::from_fn(n, n, |r, c| match (r < N_MECH, c < N_MECH) {
            (true, true) => a[(r, c)],
            (true, false) => b[(r, c - N_MECH)],
            (false, true) => g[(r - N_MECH, c)] * it,
            (false, false) => {
                if r == c {
                    -it
                } else {
                    0.0
                }
            }
        })
    }

    /// Eigen-analysis of the linearised model: one [`Mode`] per complex-conjugate pair (over-damped real
    /// pairs are skipped), sorted by natural frequency. Mode shapes come from inverse iteration on `A`.
    /// Empty if the eigenvalue iteration does not converge (bounded, see [`RideModel::max_eigen_rad_per_s`]).
    pub fn modes(&self) -> Vec<Mode> {
        let a = self.state_matrix();
        let (m, _, _) = self.linear_matrices();
        let Some(eig) = eigenvalues(&a) else {
            return Vec::new();
        };
        let ad =
            DMatrix::<Complex<f64>>::from_fn(N_MECH, N_MECH, |r, c| Complex::new(a[(r, c)], 0.0));
        let mut modes = Vec::new();
        for lam in eig.iter().filter(|l| l.im > 1e-9) {
            let shift = *lam + Complex::new(1e-9 * lam.norm(), 1e-9 * lam.norm());
            let mut shifted = ad.clone();
            for d in 0..N_MECH {
                shifted[(d, d)] -= shift;
            }
            let lu = shifted.lu();
            let mut v = DVector::<Complex<f64>>::from_element(N_MECH, Complex::new(1.0, 0.3));
            for _ in 0..3 {
                let Some(w) = lu.solve(&v) else { break };
                let n = w.norm();
                v = w / Complex::new(n, 0.0);
            }
            // Kinetic-energy share of each coordinate identifies the mode.
            let share: Vec<f64> = (0..N_DOF).map(|j| m[(j, j)] * v[j].norm_sqr()).collect();
            let dom = (0..N_DOF)
                .max_by(|&p, &q| share[p].total_cmp(&share[q]))
                .unwrap_or(0);
            // Rotate so the dominant entry is real and positive, then keep the real part.
            let phase = v[dom] / Complex::new(v[dom].norm(), 0.0);
            let scale = Complex::new(v[dom].norm(), 0.0) * phase;
            let initial_state: [f64; N_MECH] = std::array::from_fn(|j| (v[j] / scale).re);
            let shape: [f64; N_DOF] = std::array::from_fn(|j| initial_state[j]);
            let kind = match dom {
                I_BOUNCE => "bounce",
                I_PITCH => "pitch",
                I_ROLL => "roll",
                _ => "wheel hop",
            };
            let wn = lam.norm();
            modes.push(Mode {
                kind,
                dominant_dof: dom,
                natural_hz: wn / (2.0 * std::f64::consts::PI),
                damped_hz: lam.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -lam.re / wn,
                shape,
                initial_state,
            });
        }
        modes.sort_by(|p, q| p.natural_hz.total_cmp(&q.natural_hz));
        modes
    }

    /// Largest eigenvalue magnitude of the linearised closed loop ([`RideModel::closed_loop_matrix`],
    /// the lag included), rad/s (sets the stable RK4 step). If the eigenvalue iteration does not converge,
    /// the Gershgorin bound (largest absolute row sum), which is never below the true value.
    pub fn max_eigen_rad_per_s(&self) -> f64 {
        let a = self.closed_loop_matrix();
        match dyn_eigenvalues(&a) {
            Some(eig) => eig.iter().map(|l| l.norm()).fold(0.0, f64::max),
            None => a
                .row_iter()
                .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0, f64::max),
        }
    }

    /// Largest step the simulation accepts: at most 1/20 of the period of the fastest mode and inside
    /// RK4's stability region with margin (|λ| h ≤ 2.5), s.
    pub fn max_step_s(&self) -> f64 {
        step_limit_s(self.max_eigen_rad_per_s())
    }

    /// Whether the step `dt_s` (s) is at most [`RideModel::max_step_s`]. Decided first by an upper bound
    /// on the largest eigenvalue magnitude (the largest absolute row sum of the balanced closed-loop
    /// matrix, see `balanced_radius_bound`): a step within the limit of that bound is within the exact
    /// limit, since the limit falls as |λ| grows. Only a step the bound cannot decide costs the
    /// eigen-analysis, so a sweep's points are checked in a few microseconds each.
    pub fn step_within_limit(&self, dt_s: f64) -> bool {
        let bound = balanced_radius_bound(self.closed_loop_matrix());
        dt_s <= step_limit_s(bound) || dt_s <= self.max_step_s()
    }
}

/// The step limit for a fastest eigenvalue magnitude `lam_rad_per_s`: 1/20 of its period and
/// |λ| h ≤ 2.5 (RK4's stability region with margin), s.
fn step_limit_s(lam_rad_per_s: f64) -> f64 {
    let f_max = lam_rad_per_s / (2.0 * std::f64::consts::PI);
    (1.0 / (20.0 * f_max)).min(2.5 / lam_rad_per_s)
}

/// An upper bound on the spectral radius of `a`: Osborne's diagonal balancing (rows and columns scaled
/// by powers of 2 until their off-diagonal norms agree to a factor 0.95, as LAPACK's `gebal` does; a
/// similarity, so the eigenvalues stay), then the largest absolute row sum (every eigenvalue lies in a
/// Gershgorin disc). For a ride model the balancing takes a stiffness row k/m to about its frequency
/// sqrt(k/m), so the bound is close to the fastest mode. NaN entries give NaN (never within a limit).
pub(super) fn balanced_radius_bound(mut a: DMatrix<f64>) -> f64 {
    let n = a.nrows();
    for _sweep in 0..32 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += a[(j, i)].abs();
                r += a[(i, j)].abs();
            }
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let mut f = 1.0;
            let (mut cs, mut rs) = (c, r);
            while cs < rs / 2.0 {
                cs *= 2.0;
                rs /= 2.0;
                f *= 2.0;
            }
            while cs >= rs * 2.0 {
                cs /= 2.0;
                rs *= 2.0;
                f /= 2.0;
            }
            if (cs + rs) < 0.95 * (c + r) {
                changed = true;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    a.row_iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
