//! Building the ride model from its spec: the parameters per corner and the spec → law mapping (one
//! exhaustive `match` over the control kinds, [`RideModel::assemble`]), then the LQR gain designed on that
//! open loop ([`super::lqr`]) and the closed loop of any law with a lagged actuator checked stable.

use super::feedback::FeedbackGain;
use super::law::{Actuation, Law, SemiActive, Velocity};
use super::layout::Corners;
use super::lqr;
use super::model::RideModel;
use super::spec::SuspensionSpec;
use super::ControlSpec;
use crate::error::Invalid;
use crate::vehicle::{RideParams, DEFAULT_GRAVITY_M_PER_S2};

impl RideModel {
    /// Build the model (see [`RideModel::build`]).
    ///
    /// # Panics
    /// If the spec's LQR cannot be designed or a lagged closed loop is unstable (use
    /// [`RideModel::build`] to get the reason as a value; the scenario loader does).
    pub fn new(p: &RideParams, s: &SuspensionSpec) -> Self {
        Self::with_gravity(p, s, DEFAULT_GRAVITY_M_PER_S2)
    }

    /// As [`RideModel::new`] with an explicit gravitational acceleration (for the static tyre loads), m/s².
    ///
    /// # Panics
    /// As [`RideModel::new`].
    pub fn with_gravity(p: &RideParams, s: &SuspensionSpec, g_m_per_s2: f64) -> Self {
        Self::build(p, s, g_m_per_s2).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Build the model. A fully active law scales the springs by `active_spring_scale`; the semi-active
    /// damper replaces the passive one; the LQR gain is designed here and its closed loop checked stable
    /// (an [`Invalid`] at `control.lqr` otherwise), as is the closed loop of any law whose actuator lags
    /// (at `actuator.bandwidth_hz`).
    pub fn build(p: &RideParams, s: &SuspensionSpec, g_m_per_s2: f64) -> Result<Self, Invalid> {
        let mut model = Self::assemble(p, s, g_m_per_s2);
        if let Some(ControlSpec::Lqr(l)) = &s.law() {
            let k = lqr::design(&model, &l.weights).map_err(|m| Invalid::new("control.lqr", m))?;
            model.set_lqr_gain(k);
            lqr::check_closed_loop(&model).map_err(|m| Invalid::new("control.lqr", m))?;
        } else if let Some(ControlSpec::StateFeedback(_)) = &s.law() {
            // The file's gain, checked as the LQR's is (the lag included if there is one).
            lqr::check_closed_loop(&model)
                .map_err(|m| Invalid::new("control.state_feedback.gain", m))?;
        } else if model.lagged() {
            lqr::check_closed_loop(&model).map_err(|m| Invalid::new("actuator.bandwidth_hz", m))?;
        }
        Ok(model)
    }

    /// The model of `s` on `p` with every law but the LQR resolved (an `lqr` law is left passive here:
    /// its gain is designed on this open loop by [`RideModel::build`]). A fully active
    /// law scales the springs by `active_spring_scale`; the semi-active damper replaces the passive one.
    fn assemble(p: &RideParams, s: &SuspensionSpec, g_m_per_s2: f64) -> Self {
        let (lf, lr, half_t) = (
            p.cg_to_front_axle_m,
            p.cg_to_rear_axle_m,
            0.5 * p.track_width_m,
        );
        let law = s.law();
        let scale = if s.fully_active() {
            s.active_spring_scale
        } else {
            1.0
        };
        let semi = matches!(law, Some(ControlSpec::SemiActive(_)));
        let wheelbase = lf + lr;
        // Static sprung load per corner from the moment balance about each axle.
        let sprung_front = 0.5 * p.sprung_mass_kg * g_m_per_s2 * lr / wheelbase;
        let sprung_rear = 0.5 * p.sprung_mass_kg * g_m_per_s2 * lf / wheelbase;
        let (muf, mur) = (p.unsprung_mass_front_kg, p.unsprung_mass_rear_kg);
        // A front and a rear value as the four corners.
        let axles = |front: f64, rear: f64| Corners::new(front, front, rear, rear);
        let m_u = axles(muf, mur);
        let mut model = Self {
            m_s: p.sprung_mass_kg,
            i_x: p.roll_inertia_kg_m2,
            i_y: p.pitch_inertia_kg_m2,
            x_c: axles(lf, -lr),
            y_c: Corners::new(half_t, -half_t, half_t, -half_t),
            m_u,
            k_t: axles(
                p.tyre_stiffness_front_n_per_m,
                p.tyre_stiffness_rear_n_per_m,
            ),
            k_s: axles(
                scale * p.spring_stiffness_front_n_per_m,
                scale * p.spring_stiffness_rear_n_per_m,
            ),
            c_s: if semi {
                Corners::zeros()
            } else {
                axles(p.damper_front_n_s_per_m, p.damper_rear_n_s_per_m)
            },
            act: Actuation::passive(),
            n_static: axles(
                sprung_front + muf * g_m_per_s2,
                sprung_rear + mur * g_m_per_s2,
            ),
            inv_m_s: 1.0 / p.sprung_mass_kg,
            inv_i_y: 1.0 / p.pitch_inertia_kg_m2,
            inv_i_x: 1.0 / p.roll_inertia_kg_m2,
            inv_m_u: m_u.map(|m| 1.0 / m),
        };
        let Some(law) = law else {
            return model;
        };
        let a = &s.actuator;
        model.act = Actuation {
            law: match law {
                ControlSpec::SemiActive(sa) => {
                    let (ga, gb) = sa.desired_gains();
                    Law::SemiActive(SemiActive {
                        desired: Velocity { a: ga, b: gb },
                        c_min: sa.c_min_n_s_per_m,
                        c_max: sa.c_max_n_s_per_m,
                    })
                }
                ControlSpec::Lqr(_) => Law::Passive, // designed by `build`, on this open loop
                ControlSpec::Skyhook(s) => Law::Velocity(Velocity {
                    a: s.c_sky_n_s_per_m,
                    b: 0.0,
                }),
                ControlSpec::Groundhook(s) => Law::Velocity(Velocity {
                    a: 0.0,
                    b: s.c_gnd_n_s_per_m,
                }),
                ControlSpec::Hybrid(s) => Law::Velocity(Velocity {
                    a: s.alpha * s.c_sky_n_s_per_m,
                    b: (1.0 - s.alpha) * s.c_gnd_n_s_per_m,
                }),
                ControlSpec::StateFeedback(sf) => {
                    Law::StateFeedback(Box::new(FeedbackGain::new(sf, &model.x_c, &model.y_c)))
                }
            },
            force_max_n: a.force_max_n.unwrap_or(f64::INFINITY),
            limited: a.force_max_n.is_some(),
            inv_tau_per_s: a.time_constant_s().map_or(0.0, |t| 1.0 / t),
            lagged: a.bandwidth_hz.is_some(),
            copper_w_per_n2: a.copper_coefficient(),
            powered: if semi { 0.0 } else { 1.0 },
            electrical_is_mechanical: !semi && a.copper_coefficient() == 0.0,
        };
        model
    }
}
