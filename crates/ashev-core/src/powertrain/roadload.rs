//! Road load at the wheels over one backward step: aerodynamic drag, rolling resistance, and the inertia of
//! the car and its wheels.
//!
//! Over a step the cycle speed is linear, `v0 → v1`. Each term is integrated exactly for that speed:
//! aero `∫ ½ρC_dA v³ dt = ½ρC_dA · h (v0 + v1)(v0² + v1²)/4`, rolling `∫ m g c_rr v dt = m g c_rr v̄ h`,
//! kinetic `½ m (v1² − v0²)` and wheel rotation `½ J_w (v1² − v0²)/r²` (all four wheels). The step's
//! wheel power is their sum over `h`; the wheel speed is `v̄/r` and the wheel torque the power over that
//! speed, so the work handed to the driveline is exactly the work the road takes. Rolling resistance acts
//! only while moving (it is `m g c_rr v`, zero at rest), the road is level.

use crate::vehicle::Vehicle;

/// Glider and wheel parameters of the road load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoad {
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Gravity, m/s².
    pub gravity_m_per_s2: f64,
    /// Rolling-resistance coefficient.
    pub rolling_resistance_coefficient: f64,
    /// `½ ρ C_d A`, kg/m.
    pub half_rho_cda_kg_per_m: f64,
    /// Rolling radius, m.
    pub wheel_radius_m: f64,
    /// Rotational inertia of all four wheels, kg·m².
    pub wheels_inertia_kg_m2: f64,
}

/// What the road takes over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelDemand {
    /// Mean vehicle speed, m/s.
    pub speed_mean_m_per_s: f64,
    /// Mean wheel speed, rad/s.
    pub wheel_speed_rad_per_s: f64,
    /// Mean tractive power at the wheels (negative when braking), W.
    pub power_w: f64,
    /// Aerodynamic drag work, J.
    pub aero_j: f64,
    /// Rolling-resistance work, J.
    pub rolling_j: f64,
    /// Change of the car's translational kinetic energy, J.
    pub translational_j: f64,
    /// Change of the wheels' rotational energy, J.
    pub wheel_rotation_j: f64,
    /// Distance travelled, m.
    pub distance_m: f64,
}

impl RoadLoad {
    /// The road load of `vehicle` (mass [`Vehicle::total_mass_kg`], wheel inertia × 4).
    pub fn of(vehicle: &Vehicle) -> Self {
        let l = &vehicle.road_load;
        Self {
            mass_kg: vehicle.total_mass_kg(),
            gravity_m_per_s2: l.gravity_m_per_s2,
            rolling_resistance_coefficient: l.rolling_resistance_coefficient,
            half_rho_cda_kg_per_m: 0.5
                * l.air_density_kg_per_m3
                * l.drag_coefficient
                * l.frontal_area_m2,
            wheel_radius_m: l.wheel_radius_m,
            wheels_inertia_kg_m2: 4.0 * l.wheel_inertia_kg_m2,
        }
    }

    /// Mass plus the wheels' inertia referred to the road, `m + J_w / r²`, kg.
    pub fn effective_mass_kg(&self) -> f64 {
        self.mass_kg + self.wheels_inertia_kg_m2 / (self.wheel_radius_m * self.wheel_radius_m)
    }

    /// Kinetic energy of the car and its wheels at speed `v`, J.
    pub fn kinetic_energy_j(&self, speed_m_per_s: f64) -> f64 {
        0.5 * self.effective_mass_kg() * speed_m_per_s * speed_m_per_s
    }

    /// Steady road-load power at constant speed `v`: `½ρC_dA v³ + m g c_rr v`, W.
    pub fn cruise_power_w(&self, speed_m_per_s: f64) -> f64 {
        let v = speed_m_per_s;
        self.half_rho_cda_kg_per_m * v * v * v
            + self.mass_kg * self.gravity_m_per_s2 * self.rolling_resistance_coefficient * v
    }

    /// The exact demand of a step of `dt_s` with the speed linear from `v0` to `v1` (see the module docs).
    pub fn over_step(&self, dt_s: f64, v0_m_per_s: f64, v1_m_per_s: f64) -> WheelDemand {
        let (v0, v1) = (v0_m_per_s, v1_m_per_s);
        let v_mean = 0.5 * (v0 + v1);
        let aero_j = self.half_rho_cda_kg_per_m * dt_s * (v0 + v1) * (v0 * v0 + v1 * v1) / 4.0;
        let rolling_j = self.mass_kg
            * self.gravity_m_per_s2
            * self.rolling_resistance_coefficient
            * v_mean
            * dt_s;
        let dv2 = v1 * v1 - v0 * v0;
        let translational_j = 0.5 * self.mass_kg * dv2;
        let r = self.wheel_radius_m;
        let wheel_rotation_j = 0.5 * self.wheels_inertia_kg_m2 * dv2 / (r * r);
        WheelDemand {
            speed_mean_m_per_s: v_mean,
            wheel_speed_rad_per_s: v_mean / r,
            power_w: (aero_j + rolling_j + translational_j + wheel_rotation_j) / dt_s,
            aero_j,
            rolling_j,
            translational_j,
            wheel_rotation_j,
            distance_m: v_mean * dt_s,
        }
    }
}
