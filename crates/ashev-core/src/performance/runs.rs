//! The full-load runs on a [`FullLoad`]: the acceleration from rest through the shift schedule, the
//! maximum speed and the steepest grade held at a speed by the engine alone.
//!
//! # Acceleration from rest
//! `m_eq(g, v) dv/dt = F(g, v) − F_road(v)` (see [`super::full_load`]), integrated with RK4
//! ([`crate::numerics::rk4`]) in steps of [`STEP_S`]. The gear of each step is the shift schedule's at
//! full load ([`full_load_gear`]): with kickdown (the default) the gear whose full-load force is the
//! largest at the speed without over-speeding the engine, where the backward model's kickdown goes at full
//! demand (its own [`ShiftSchedule::select`] can stay in a gear that has reached the engine's top speed
//! while the demand is above 85 % of the next gear's capacity, so it is not asked here); without
//! kickdown the speed schedule's gear. The time a speed is first reached is interpolated linearly
//! within the step. The run stops once every speed asked for is reached, or at [`RUN_LIMIT_S`], or when the car
//! has stopped accelerating below the maximum speed it can reach (a speed above that maximum is never
//! reached: it is reported as such, never as a number).
//!
//! # Maximum speed
//! The highest speed at which some gear's full-load force still meets the level road force without
//! over-speeding the engine: per gear, a scan down from the gear's speed limit for the first speed
//! with `F ≥ F_road`, refined by bisection; the best gear's.
//!
//! # Gradeability
//! At speed `v`, gear by gear, the engine-alone force `F_e` against `½ρC_dA v² + m g (c_rr cos θ + sin θ)`:
//! with `A = F_e − ½ρC_dA v²` and `R = m g √(1 + c_rr²)`, `θ = asin(A / R) − atan(c_rr)`, grade
//! `100 tan θ` %; the best gear's. None if no gear holds `v` on the level.

use nalgebra::SVector;

use crate::numerics::rk4;
use crate::powertrain::driveline::ShiftSchedule;

use super::full_load::{FullLoad, STEP_S};

/// The longest acceleration run, s.
pub const RUN_LIMIT_S: f64 = 300.0;
/// Speed resolution of the maximum-speed search, m/s.
const SPEED_TOLERANCE_M_PER_S: f64 = 1e-6;
/// Points of the maximum-speed scan per gear.
const SCAN_POINTS: usize = 2000;

/// The times a full-load run from rest first reaches each of the speeds asked for, s (None: not reached).
pub fn times_to_speeds(
    car: &FullLoad,
    speeds_m_per_s: &[f64],
    v_max_m_per_s: f64,
) -> Vec<Option<f64>> {
    let mut shift: ShiftSchedule = car.powertrain().shift_schedule().clone();
    let mut times = vec![None; speeds_m_per_s.len()];
    // Below this the car is taken to have stopped accelerating towards its maximum speed.
    let top = v_max_m_per_s - 1e-3;
    let reachable = |v: f64| v < top;
    let (mut t, mut v) = (0.0, 0.0);
    while t < RUN_LIMIT_S
        && speeds_m_per_s
            .iter()
            .zip(&times)
            .any(|(s, got)| got.is_none() && reachable(*s))
    {
        let gear = full_load_gear(car, &mut shift, v);
        let mut rhs = |_t: f64, x: &SVector<f64, 1>| {
            let vx = x[0].max(0.0);
            let f = car.all_sources(gear, vx);
            SVector::<f64, 1>::new(
                ((f.tractive_n - car.road_force_n(vx, 0.0)) / f.equivalent_mass_kg).max(0.0),
            )
        };
        let v_next = rk4::step(&mut rhs, t, &SVector::<f64, 1>::new(v), STEP_S)[0];
        for (s, got) in speeds_m_per_s.iter().zip(times.iter_mut()) {
            if got.is_none() && *s <= v_next && reachable(*s) {
                *got = Some(t + STEP_S * (s - v) / (v_next - v));
            }
        }
        if v_next <= v {
            break;
        }
        t += STEP_S;
        v = v_next;
    }
    times
}

/// The gear (0 = first) at full load at speed `v` (see the module docs); `shift` is the powertrain's
/// schedule, stepped along the run for its hysteresis.
pub fn full_load_gear(car: &FullLoad, shift: &mut ShiftSchedule, speed_m_per_s: f64) -> usize {
    let pt = car.powertrain();
    if !shift.kickdown() {
        return shift.select(speed_m_per_s, f64::INFINITY, |g| {
            pt.gear_capacity_w(g, speed_m_per_s)
        });
    }
    (0..car.gear_count())
        .filter(|&g| !car.over_speed(g, speed_m_per_s))
        .map(|g| (car.all_sources(g, speed_m_per_s).tractive_n, g))
        // The lowest gear among equals.
        .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
        .map_or(0, |(_, g)| g)
}

/// The maximum speed on the level with every source at its limit, m/s (see the module docs); 0 if the
/// car cannot move off.
pub fn max_speed_m_per_s(car: &FullLoad) -> f64 {
    (0..car.gear_count())
        .map(|g| {
            top_of_gear(car, g, |v| {
                car.all_sources(g, v).tractive_n - car.road_force_n(v, 0.0)
            })
        })
        .fold(0.0, f64::max)
}

/// The highest speed in `[0, limit of gear g]` with `excess(v) ≥ 0`, m/s (0 if there is none).
fn top_of_gear(car: &FullLoad, g: usize, excess: impl Fn(f64) -> f64) -> f64 {
    let limit = car.gear_speed_limit_m_per_s(g);
    if excess(limit) >= 0.0 {
        return limit;
    }
    let dv = limit / SCAN_POINTS as f64;
    let Some(i) = (0..SCAN_POINTS)
        .rev()
        .find(|&i| excess(i as f64 * dv) >= 0.0)
    else {
        return 0.0;
    };
    let (mut lo, mut hi) = (i as f64 * dv, (i + 1) as f64 * dv);
    while hi - lo > SPEED_TOLERANCE_M_PER_S {
        let mid = 0.5 * (lo + hi);
        if excess(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The steepest grade the engine alone holds at speed `v`, and the gear (0 = first) that holds it
/// (see the module docs); None if no gear holds `v` on the level, or if in no gear the HEV's motor can
/// generate the electrical accessories' load (the battery would pay for them). A force above `R` would hold any
/// slope; the formula ends at `A = R`, which is what is then reported (no car of the allowed inputs
/// comes near: it takes more tractive force than the car's weight).
pub fn grade_at(car: &FullLoad, speed_m_per_s: f64) -> Option<(f64, usize)> {
    let l = car.powertrain().road_load();
    let weight = l.mass_kg * l.gravity_m_per_s2;
    let c_rr = l.rolling_resistance_coefficient;
    let r = weight * (1.0 + c_rr * c_rr).sqrt();
    (0..car.gear_count())
        .filter(|&g| !car.over_speed(g, speed_m_per_s))
        .filter_map(|g| {
            let aero = l.half_rho_cda_kg_per_m * speed_m_per_s * speed_m_per_s;
            Some((car.engine_alone(g, speed_m_per_s)?.tractive_n - aero, g))
        })
        .filter(|(a, _)| *a >= weight * c_rr)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(a, g)| {
            let theta = (a / r).min(1.0).asin() - c_rr.atan();
            (100.0 * theta.tan(), g)
        })
}
