//! The linearised model (tyres always in contact): mass, damping and stiffness matrices, the state
//! matrix, its modes, and the largest stable step they set.

use super::model::{RideModel, State, I_BOUNCE, I_PITCH, I_ROLL, I_WHEEL, N_DOF, N_MECH};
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
    /// Undamped natural frequency |λ| / 2π, Hz.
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

    /// Mass, damping and stiffness matrices of the linearised model (tyres always in contact, skyhook as an
    /// actuator force `-C_sky ż_b,i` between body and wheel, so `C` is not symmetric then), in the
    /// coordinates `q`.
    pub fn linear_matrices(&self) -> (DofMatrix, DofMatrix, DofMatrix) {
        let mut m = DofMatrix::zeros();
        let mut c = DofMatrix::zeros();
        let mut k = DofMatrix::zeros();
        m[(I_BOUNCE, I_BOUNCE)] = self.m_s;
        m[(I_PITCH, I_PITCH)] = self.i_y;
        m[(I_ROLL, I_ROLL)] = self.i_x;
        for (corner, &w) in I_WHEEL.iter().enumerate() {
            m[(w, w)] = self.m_u[corner];
            // Suspension element between body corner (J_c q) and wheel c: coupling vector b = J_c - e_w.
            let s = self.jacobian(corner);
            let mut b = s;
            b[w] = -1.0;
            k += b * b.transpose() * self.k_s[corner];
            c += b * b.transpose() * self.c_s[corner];
            // Skyhook: a force set by the body corner's absolute velocity (s · q̇), acting between body and
            // wheel like the suspension (b): not symmetric.
            c += b * s.transpose() * self.c_sky;
            k[(w, w)] += self.k_t[corner];
        }
        (m, c, k)
    }

    /// State matrix `A` of the linearised model: `d[q, q̇]/dt = A [q, q̇]`.
    pub fn state_matrix(&self) -> SMatrix<f64, N_MECH, N_MECH> {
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

    /// Largest eigenvalue magnitude of the linearised model, rad/s (sets the stable RK4 step).
    /// If the eigenvalue iteration does not converge, the Gershgorin bound (largest absolute row sum of
    /// `A`), which is never below the true value.
    pub fn max_eigen_rad_per_s(&self) -> f64 {
        let a = self.state_matrix();
        match eigenvalues(&a) {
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
        let lam = self.max_eigen_rad_per_s();
        let f_max = lam / (2.0 * std::f64::consts::PI);
        (1.0 / (20.0 * f_max)).min(2.5 / lam)
    }
}
