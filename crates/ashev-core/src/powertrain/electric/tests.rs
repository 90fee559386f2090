//! Tests of the electrical side: the bus, the motor and the battery.

mod bus {
    use crate::powertrain::electric::*;
    use std::path::Path;

    fn electric(soc: f64) -> Electric {
        let m = crate::map_file::load::<crate::powertrain::electric::motor::MotorMap>(
            "mc_ac75",
            Path::new("."),
        )
        .unwrap()
        .scaled_to_max_power(13_500.0)
        .unwrap();
        let b = crate::map_file::load::<crate::powertrain::electric::battery::BatteryModule>(
            "ess_pb25",
            Path::new("."),
        )
        .unwrap()
        .pack(14, 1.0)
        .unwrap();
        Electric::new(m, b, 1.7368, 20.0, soc, 0.0, 700.0)
    }

    /// Largest `x` in `[lo, hi]` with `ok(x)`, given `ok(lo)` (bisection, 48 halvings): the method the
    /// exact solve replaced, kept as the reference.
    fn bisect(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
        let (mut a, mut b) = (lo, hi);
        for _ in 0..48 {
            let m = 0.5 * (a + b);
            if ok(m) {
                a = m;
            } else {
                b = m;
            }
        }
        a
    }

    /// The motor limits as they were computed before the exact solve: by bisection on the lookup.
    fn limits_by_bisection(e: &Electric, w_shaft: f64, other: f64, dt: f64) -> (f64, f64) {
        let k = e.coupler_ratio();
        let w_in = w_shaft.max(0.0);
        let (p_dis, p_chg) = e.battery_limits_over_w(dt);
        let t_hi = e.motor().torque_max_n_m(k * w_in) * k;
        let t_lo = e.motor().torque_min_n_m(k * w_in) * k;
        let power = |t: f64| e.motor_power_w(w_in, t);
        let avail = p_dis - other;
        let t_max = if avail <= 0.0 || t_hi <= 0.0 {
            0.0
        } else if power(t_hi) <= avail {
            t_hi
        } else {
            bisect(0.0, t_hi, |t| power(t) <= avail)
        };
        let avail_chg = p_chg - other;
        let t_min = if avail_chg >= 0.0 || t_lo >= 0.0 {
            0.0
        } else {
            let p_lo = power(t_lo);
            if p_lo >= 0.0 {
                0.0
            } else if p_lo >= avail_chg {
                t_lo
            } else {
                -bisect(0.0, -t_lo, |t| power(-t) >= avail_chg)
            }
        };
        (t_max, t_min)
    }

    #[test]
    fn exact_motor_limits_agree_with_the_bisection_and_stay_within_the_battery() {
        // Speeds: every motor-map breakpoint (cell edges), midpoints, zero, the map's maximum and beyond;
        // loads from none to more than the battery gives; SOCs where the discharge limit, the charge
        // limit (and at full charge only the accessories) bind.
        let base = electric(0.65);
        let k = base.coupler_ratio();
        let axis = base.motor().speed_axis_rad_per_s().to_vec();
        let mut speeds: Vec<f64> = axis.iter().map(|w| w / k).collect();
        speeds.extend(axis.windows(2).map(|w| 0.5 * (w[0] + w[1]) / k));
        speeds.extend(axis.windows(2).map(|w| (0.9 * w[0] + 0.1 * w[1]) / k));
        speeds.extend([0.0, 1e-6, 0.5, 3.0, 1.2 * axis[axis.len() - 1] / k]);
        let mut n_solved = 0;
        for (soc, dt) in [
            (0.0, 1e-3),
            (1e-9, 1e-3),
            (0.02, 1.0),
            (0.3, 1e-3),
            (0.65, 1.0),
            (0.97, 1e-3),
            (0.999_999, 1.0),
            (1.0 - 1e-9, 1e-3),
            (1.0, 1e-3),
        ] {
            let e = electric(soc);
            let (p_dis, p_chg) = e.battery_limits_over_w(dt);
            let mut loads = vec![-20_000.0, -5000.0, -700.0, 0.0, 300.0, 700.0, 3000.0];
            for f in [0.1, 0.5, 0.9, 0.99, 1.0, 1.01] {
                loads.push(f * p_dis);
                loads.push(f * p_chg);
            }
            for &w in &speeds {
                for &other in &loads {
                    let (hi, lo) = e.motor_limits_at_shaft(w, other, dt);
                    let (hi_b, lo_b) = limits_by_bisection(&e, w, other, dt);
                    // The bisection stops 2^-48 of the range short, and below 1e-9 N·m (inverter off)
                    // it still counts a torque as free: agreement to 1e-8 N·m.
                    assert!(
                        (hi - hi_b).abs() <= 1e-8,
                        "soc {soc} w {w} load {other}: {hi} vs {hi_b}"
                    );
                    assert!(
                        (lo - lo_b).abs() <= 1e-8,
                        "soc {soc} w {w} load {other}: {lo} vs {lo_b}"
                    );
                    // Never beyond the battery's headroom (exactly, by the lookup itself).
                    // Where the battery binds, the bus demand (motor + other loads, as the battery sees
                    // it) is within its limits exactly.
                    let t_hi = k * e.motor().torque_max_n_m(k * w.max(0.0));
                    let t_lo = k * e.motor().torque_min_n_m(k * w.max(0.0));
                    if hi > 0.0 && hi < t_hi {
                        assert!(e.motor_power_w(w, hi) + other <= p_dis);
                    }
                    if lo < 0.0 && lo > t_lo {
                        assert!(e.motor_power_w(w, lo) + other >= p_chg);
                    }
                    n_solved +=
                        usize::from(hi > 1e-6 && hi < t_hi) + usize::from(lo < -1e-6 && lo > t_lo);
                }
            }
        }
        // The battery did bind in many of the cases (the solve is exercised, not only the motor curves).
        assert!(n_solved > 100, "{n_solved}");
    }

    #[test]
    fn located_speed_gives_the_same_power_and_limits() {
        let e = electric(0.9);
        for w in [0.0, 1.0, 60.0, 200.0, 602.9, 2000.0] {
            let s = e.motor_speed(w);
            assert_eq!(
                e.motor_limits_at(&s, 700.0, 1e-3),
                e.motor_limits_at_shaft(w, 700.0, 1e-3)
            );
            for t in [-400.0, -100.0, -1e-12, 0.0, 3.0, 47.1, 300.0] {
                assert_eq!(
                    e.motor_power_at(&s, t).to_bits(),
                    e.motor_power_w(w, t).to_bits(),
                    "{w} {t}"
                );
            }
        }
    }

    #[test]
    fn a_charging_step_just_below_full_stops_at_full_and_refuses_the_rest() {
        // Regression: the 10 h run ended at SOC 1 + 7.8e-10, the whole last charging step accepted.
        for (soc0, demand) in [
            (1.0 - 1e-9, -5000.0),
            (1.0 - 3e-8, -1e9),
            (1.0 - 1e-15, -10.0),
        ] {
            let mut e = electric(soc0);
            let (_, p_chg) = e.battery_limits_w();
            // The motor is told: it generates no more than the pack can still take (with the accessories).
            let (_, p_full) = e.battery_limits_over_w(1e-3);
            assert!(p_full > p_chg && p_full < 0.0);
            let (_, lo) = e.motor_limits_at_shaft(300.0, 700.0, 1e-3);
            assert!(lo < 0.0 && e.motor_power_w(300.0, lo) + 700.0 >= p_full);
            let s = e.battery_step(1e-3, demand);
            assert_eq!(e.soc(), 1.0, "{soc0}");
            // Only the charge that fills the pack: I = −(1 − SOC₀) Q / (η dt), at the R-int terminal power.
            let want_i = -(1.0 - soc0) * e.capacity_a_s() / (0.9 * 1e-3);
            assert!(
                (s.current_a - want_i).abs() <= 1e-9 * want_i.abs(),
                "{soc0}"
            );
            assert!(s.terminal_w > demand.max(p_chg));
            // Bus balance: accepted + refused = demand; cell balance: chemical = terminal + loss.
            assert!((s.terminal_w - s.refused_w - demand).abs() <= 1e-9 * demand.abs());
            assert!((s.chemical_w - s.terminal_w - s.loss_w).abs() <= 1e-9);
            assert!(s.loss_w >= 0.0);
            // Chemical energy in = V_oc × charge stored.
            let stored_j = (1.0 - soc0) * e.capacity_a_s() * e.voc_v(soc0);
            assert!((-s.chemical_w * 1e-3 - stored_j).abs() <= 1e-6 * stored_j.max(1e-9));
            // Full: nothing more goes in.
            let s = e.battery_step(1e-3, demand);
            assert_eq!((e.soc(), s.terminal_w, s.current_a), (1.0, 0.0, 0.0));
        }
        // The same at empty.
        let mut e = electric(1e-9);
        let s = e.battery_step(1e-3, 5000.0);
        assert!((0.0..1e-18).contains(&e.soc()), "{}", e.soc());
        assert!(s.unmet_w > 0.0 && (s.terminal_w + s.unmet_w - 5000.0).abs() < 1e-9);
    }

    #[test]
    fn battery_current_solves_the_r_int_quadratic_and_charge_is_counted() {
        let mut e = electric(0.65);
        let voc = e.voc_v(0.65);
        let step = e.battery_step(10.0, 5000.0);
        let r = e.pack().resistance_discharge_ohm(0.65, 20.0);
        // Truth: P = V_oc I − R I².
        let i = step.current_a;
        assert!((voc * i - r * i * i - 5000.0).abs() < 1e-6);
        assert!((step.voltage_v * i - 5000.0).abs() < 1e-6);
        assert!((e.soc() - (0.65 - i * 10.0 / (25.0 * 3600.0))).abs() < 1e-15);
        let soc0 = e.soc();
        let step = e.battery_step(10.0, -3000.0);
        assert!(step.current_a < 0.0);
        assert!((e.soc() - (soc0 - 0.9 * step.current_a * 10.0 / (25.0 * 3600.0))).abs() < 1e-15);
        assert!((step.chemical_w - step.terminal_w - step.loss_w).abs() < 1e-9);
        assert!(step.loss_w > 0.0);
    }

    #[test]
    fn power_limits_keep_the_terminal_voltage_within_the_module_limits() {
        for soc in [0.05, 0.3, 0.65, 0.95] {
            let mut e = electric(soc);
            let (dis, chg) = e.battery_limits_w();
            assert!(dis > 0.0 && chg < 0.0, "{soc}");
            let s = e.battery_step(1e-3, 1e9);
            assert!(s.voltage_v >= 14.0 * 9.5 - 1e-6, "{soc}: {}", s.voltage_v);
            assert!(s.unmet_w > 0.0);
            let s = e.battery_step(1e-3, -1e9);
            assert!(s.voltage_v <= 14.0 * 16.5 + 1e-6, "{soc}: {}", s.voltage_v);
            assert!(s.refused_w > 0.0);
        }
    }

    #[test]
    fn motor_limits_respect_the_battery_and_do_not_regenerate_at_standstill() {
        let e = electric(0.65);
        let k = 1.7368;
        let (hi, lo) = e.motor_limits_at_shaft(200.0, 700.0, 1e-3);
        assert!((hi - k * e.motor().torque_max_n_m(k * 200.0)).abs() < 1e-9);
        assert!((lo - k * e.motor().torque_min_n_m(k * 200.0)).abs() < 1e-9);
        // A large other load leaves less for the motor.
        let (dis, _) = e.battery_limits_w();
        let (hi2, _) = e.motor_limits_at_shaft(200.0, dis - 2000.0, 1e-3);
        assert!(hi2 < hi);
        assert!(e.motor_power_w(200.0, hi2) <= 2000.0 + 1e-6);
        let (_, lo0) = e.motor_limits_at_shaft(0.0, 700.0, 1e-3);
        assert_eq!(lo0, 0.0);
        assert_eq!(e.motor_power_w(100.0, 0.0), 0.0);
    }
}

mod motor {
    use crate::map_file::{builtin, parse};
    use crate::powertrain::electric::motor::*;
    use crate::resources::ResourceKind;
    use std::path::Path;

    fn ac75() -> MotorMap {
        crate::map_file::load::<crate::powertrain::electric::motor::MotorMap>(
            "mc_ac75",
            Path::new("."),
        )
        .unwrap()
    }

    fn raw_ac75() -> RawMotorMap {
        serde_yaml::from_str(builtin(ResourceKind::Motor, "mc_ac75").unwrap()).unwrap()
    }

    #[test]
    fn axes_and_limits_are_converted_from_rpm_and_ft_lbf() {
        // Truth: reference/advisor/mc_ac75.yaml `data` (rpm, ft·lbf and their converted values).
        let m = ac75();
        let s = m.speed_axis_rad_per_s();
        let t = m.torque_axis_n_m();
        assert_eq!(s.len(), 11);
        assert_eq!(t.len(), 21);
        assert!((s[1] - 104.7198).abs() < 1e-4); // 1000 rpm
        assert!((s[10] - 1047.1976).abs() < 1e-4); // 10000 rpm
        assert!((t[20] - 271.1368).abs() < 1e-4); // 200 ft·lbf × 4.448/3.281
        assert!((t[0] + 271.1368).abs() < 1e-4);
        assert_eq!(t[10], 0.0);
        assert!((m.torque_max_n_m(314.1593) - 237.516).abs() < 1e-3); // 175.2 ft·lbf at 3000 rpm
        assert!((m.torque_min_n_m(1047.1976) + 71.173).abs() < 1e-3); // -52.5 ft·lbf at 10000 rpm
        assert!((m.max_power_w() - 74_632.0).abs() < 1.0); // max_continuous_power_kW 74.632
        assert_eq!(m.overtorque_factor(), 1.8);
        assert_eq!(m.current_max_a(), 480.0);
        assert_eq!(m.voltage_min_v(), 120.0);
        assert_eq!(m.mass_kg(), 91.0);
        // efficiency row 3000 rpm, column +100 ft·lbf (index 15): 0.9
        assert_eq!(m.efficiency_map().at(3, 15), 0.9);
    }

    #[test]
    fn electrical_power_follows_advisors_loss_method() {
        // Truth: reference/advisor/mc_ac75.yaml `derived.input_power_W` (rounded to 0.1 W).
        let m = ac75();
        let s = m.speed_axis_rad_per_s().to_vec();
        let t = m.torque_axis_n_m().to_vec();
        for (i, j, want) in [
            (1, 0, -20385.0),  // 1000 rpm, -200 ft·lbf: generating, mirrored motoring loss
            (1, 20, 36401.8),  // 1000 rpm, +200 ft·lbf
            (0, 0, 8008.4),    // zero speed: losses of the lowest positive speed
            (1, 10, 848.1),    // zero torque: losses of the lowest positive torque
            (0, 10, 848.1),    // zero speed and torque
            (10, 12, 70983.5), // 10000 rpm, +40 ft·lbf
            (6, 3, -85617.0),  // 6000 rpm, -140 ft·lbf
        ] {
            let got = m.electrical_power_w(s[i], t[j]);
            assert!((got - want).abs() < 0.06, "[{i}][{j}]: {got} vs {want}");
        }
        // By hand at 1000 rpm, 20 ft·lbf: efficiency 0.77.
        let p = m.electrical_power_w(s[1], t[11]);
        assert!((p - t[11] * s[1] / 0.77).abs() < 1e-9);
    }

    #[test]
    fn lookup_between_grid_points_is_bilinear() {
        // Efficiency corners from reference/advisor/mc_ac75.yaml: rows 2000/3000 rpm, columns +60/+80 ft·lbf.
        let m = ac75();
        let (e00, e01, e10, e11) = (0.86, 0.87, 0.9, 0.9);
        let (w0, w1) = (
            2000.0 * std::f64::consts::PI / 30.0,
            3000.0 * std::f64::consts::PI / 30.0,
        );
        let (t0, t1) = (60.0 * 4.448 / 3.281, 80.0 * 4.448 / 3.281);
        let (w, t) = (250.0, 100.0);
        let (a, b) = ((w - w0) / (w1 - w0), (t - t0) / (t1 - t0));
        let want = (1.0 - a) * ((1.0 - b) * e00 + b * e01) + a * ((1.0 - b) * e10 + b * e11);
        assert!((m.efficiency(w, t) - want).abs() < 1e-12);
        // Loss between grid points is the bilinear loss (T·ω is bilinear itself).
        let loss_at = |i: usize, j: usize| {
            m.electrical_power_map_w().at(i, j)
                - m.torque_axis_n_m()[j] * m.speed_axis_rad_per_s()[i]
        };
        let want = (1.0 - a) * ((1.0 - b) * loss_at(2, 13) + b * loss_at(2, 14))
            + a * ((1.0 - b) * loss_at(3, 13) + b * loss_at(3, 14));
        assert!((m.loss_w(w, t) - want).abs() < 1e-7);
    }

    #[test]
    fn scaled_motor_has_the_torque_ratio_at_the_same_speeds() {
        let m = ac75();
        let s = m.scaled_to_max_power(13_500.0).unwrap();
        let k = 13_500.0 / m.max_power_w();
        assert!((k - 0.18089).abs() < 1e-4);
        assert!((s.max_power_w() - 13_500.0).abs() < 1e-6);
        assert_eq!(s.speed_axis_rad_per_s(), m.speed_axis_rad_per_s());
        for w in [0.0, 150.0, 400.0, 900.0] {
            assert!((s.torque_max_n_m(w) / m.torque_max_n_m(w) - k).abs() < 1e-12);
            assert!((s.torque_min_n_m(w) / m.torque_min_n_m(w) - k).abs() < 1e-12);
        }
        // Same efficiency at the scaled torque, so electrical power × k.
        let (w, t) = (300.0, 120.0);
        assert!((s.efficiency(w, t * k) - m.efficiency(w, t)).abs() < 1e-12);
        assert!((s.electrical_power_w(w, t * k) - k * m.electrical_power_w(w, t)).abs() < 1e-6);
        assert!((s.mass_kg() - 91.0 * k).abs() < 1e-12);
        assert_eq!(m.scaled_by_torque(-1.0).unwrap_err().field, "torque_scale");
    }

    #[test]
    fn bad_input_is_refused_naming_the_field() {
        let mut raw = raw_ac75();
        raw.efficiency[4][7] = -0.9;
        let e = MotorMap::new(raw).unwrap_err();
        assert_eq!(e.field, "efficiency[4][7]");
        assert!(e.message.contains("(0, 1]"));

        let mut raw = raw_ac75();
        raw.efficiency[4][7] = 1.05;
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "efficiency[4][7]");

        let mut raw = raw_ac75();
        raw.efficiency[2] = vec![0.8; 20];
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "efficiency[2]");

        let mut raw = raw_ac75();
        raw.speed_rad_per_s[5] = f64::NAN;
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "speed_rad_per_s[5]");

        let mut raw = raw_ac75();
        raw.torque_n_m[20] = 300.0;
        let e = MotorMap::new(raw).unwrap_err();
        assert_eq!(e.field, "torque_n_m[0]");
        assert!(e.message.contains("symmetric"));

        let mut raw = raw_ac75();
        raw.torque_max_n_m[3] = -5.0;
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "torque_max_n_m[3]");

        let mut raw = raw_ac75();
        raw.torque_min_n_m[3] = 5.0;
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "torque_min_n_m[3]");

        let mut raw = raw_ac75();
        raw.overtorque_factor = 0.5;
        assert_eq!(MotorMap::new(raw).unwrap_err().field, "overtorque_factor");
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = builtin(ResourceKind::Motor, "mc_ac75")
            .unwrap()
            .replace("mass_kg: 91.0", "mass_kg: 91.0\nmax_voltage_v: 400");
        let e = parse::<MotorMap>(&text, "m.yaml").unwrap_err();
        assert!(e.to_string().contains("max_voltage_v"), "{e}");
    }

    #[test]
    fn serde_round_trip() {
        let m = ac75();
        let back: MotorMap = serde_yaml::from_str(&serde_yaml::to_string(&m).unwrap()).unwrap();
        assert_eq!(m, back);
    }
}

mod battery {
    use crate::map_file::{builtin, parse};
    use crate::powertrain::electric::battery::*;
    use crate::resources::ResourceKind;
    use std::path::Path;

    fn pb25() -> BatteryModule {
        crate::map_file::load::<crate::powertrain::electric::battery::BatteryModule>(
            "ess_pb25",
            Path::new("."),
        )
        .unwrap()
    }

    fn raw_pb25() -> RawBatteryModule {
        serde_yaml::from_str(builtin(ResourceKind::Battery, "ess_pb25").unwrap()).unwrap()
    }

    #[test]
    fn table_values_match_the_reference() {
        // Truth: reference/advisor/ess_pb25.yaml `data` (mOhm values, converted by hand to ohm).
        let b = pb25();
        assert_eq!(b.voc_v(0.0, 22.0), 11.7);
        assert_eq!(b.voc_v(0.6, 22.0), 12.48);
        assert_eq!(b.voc_v(1.0, 0.0), 12.89);
        assert!((b.resistance_discharge_ohm(0.5, 22.0) - 0.0151).abs() < 1e-15); // 15.1 mOhm
        assert!((b.resistance_discharge_ohm(0.0, 40.0) - 0.0407).abs() < 1e-15); // 40.7 mOhm
        assert!((b.resistance_charge_ohm(0.6, 22.0) - 0.0231).abs() < 1e-15); // 23.1 mOhm
        assert!((b.resistance_charge_ohm(1.0, 22.0) - 0.0472).abs() < 1e-15); // 47.2 mOhm
        assert_eq!(b.capacity_ah(22.0), 25.0);
        assert_eq!(b.coulombic_efficiency(22.0), 0.9);
        assert_eq!((b.voltage_min_v(), b.voltage_max_v()), (9.5, 16.5));
        assert_eq!(b.mass_kg(), 11.0);
        assert_eq!(b.temperature_axis_c(), &[0.0, 22.0, 40.0]);
    }

    #[test]
    fn lookup_between_grid_points_is_bilinear() {
        // V_oc: 12.37 V at SOC 0.5, 12.48 V at 0.6 (reference data.ocv_V); identical rows in temperature.
        let b = pb25();
        assert!((b.voc_v(0.55, 10.0) - (12.37 + 12.48) / 2.0).abs() < 1e-12);
        let want = 0.0131 + 0.25 * (0.0123 - 0.0131); // R_dis between SOC 0.6 and 0.7
        assert!((b.resistance_discharge_ohm(0.625, 30.0) - want).abs() < 1e-12);
        // Outside the axes the edge value holds.
        assert_eq!(b.voc_v(1.2, 22.0), 12.89);
        assert_eq!(b.voc_v(-0.1, 22.0), 11.7);
    }

    #[test]
    fn located_temperature_gives_the_same_pack_values() {
        let pack = pb25().pack(14, 1.3).unwrap();
        for t in [-10.0, 0.0, 11.0, 22.0, 40.0, 55.0] {
            let at = pack.at_temperature(t);
            for soc in [-0.1, 0.0, 0.05, 0.33, 0.5, 0.6, 0.999, 1.0, 1.2] {
                let (voc, rd, rc) = pack.voc_and_resistances(&at, soc);
                assert_eq!(voc.to_bits(), pack.voc_v(soc, t).to_bits());
                assert_eq!(
                    rd.to_bits(),
                    pack.resistance_discharge_ohm(soc, t).to_bits()
                );
                assert_eq!(rc.to_bits(), pack.resistance_charge_ohm(soc, t).to_bits());
            }
        }
    }

    #[test]
    fn pack_scales_with_module_count_and_capacity() {
        let b = pb25();
        let p = b.pack(14, 1.0).unwrap();
        assert!((p.voc_v(0.65, 22.0) - 14.0 * (12.48 + 12.59) / 2.0).abs() < 1e-9);
        assert!((p.resistance_discharge_ohm(0.5, 22.0) - 14.0 * 0.0151).abs() < 1e-12);
        assert!((p.voltage_min_v() - 133.0).abs() < 1e-12);
        assert!((p.voltage_max_v() - 231.0).abs() < 1e-12);
        assert_eq!(p.mass_kg(), 154.0);
        assert_eq!(p.capacity_ah(22.0), 25.0);
        let q = b.pack(14, 2.0).unwrap();
        assert!((q.resistance_charge_ohm(0.6, 22.0) - 7.0 * 0.0231).abs() < 1e-12);
        assert_eq!(q.capacity_ah(22.0), 50.0);
        assert_eq!(q.mass_kg(), 308.0);
        assert_eq!(b.pack(0, 1.0).unwrap_err().field, "modules_in_series");
        assert_eq!(b.pack(3, 0.0).unwrap_err().field, "capacity_scale");
    }

    #[test]
    fn bad_input_is_refused_naming_the_field() {
        let mut raw = raw_pb25();
        raw.soc.swap(2, 3);
        let e = BatteryModule::new(raw).unwrap_err();
        assert_eq!(e.field, "soc[3]");

        let mut raw = raw_pb25();
        raw.resistance_charge_ohm[1][4] = -0.028;
        let e = BatteryModule::new(raw).unwrap_err();
        assert_eq!(e.field, "resistance_charge_ohm[1][4]");
        assert!(e.message.contains("(0, inf)"));

        let mut raw = raw_pb25();
        raw.open_circuit_voltage_v.pop();
        assert_eq!(
            BatteryModule::new(raw).unwrap_err().field,
            "open_circuit_voltage_v"
        );

        let mut raw = raw_pb25();
        raw.resistance_discharge_ohm[0][0] = f64::NAN;
        assert_eq!(
            BatteryModule::new(raw).unwrap_err().field,
            "resistance_discharge_ohm[0][0]"
        );

        let mut raw = raw_pb25();
        raw.coulombic_efficiency[1] = 1.1;
        assert_eq!(
            BatteryModule::new(raw).unwrap_err().field,
            "coulombic_efficiency[1]"
        );

        let mut raw = raw_pb25();
        raw.capacity_ah[2] = 0.0;
        assert_eq!(BatteryModule::new(raw).unwrap_err().field, "capacity_ah[2]");

        let mut raw = raw_pb25();
        raw.voltage_max_v = 9.0;
        let e = BatteryModule::new(raw).unwrap_err();
        assert_eq!(e.field, "voltage_max_v");
        assert!(e.message.contains("voltage_min_v"));

        let mut raw = raw_pb25();
        raw.soc = vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.5];
        assert_eq!(BatteryModule::new(raw).unwrap_err().field, "soc[10]");
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = builtin(ResourceKind::Battery, "ess_pb25")
            .unwrap()
            .replace("mass_kg: 11.0", "mass_kg: 11.0\nmodule_count: 25");
        let e = parse::<BatteryModule>(&text, "b.yaml").unwrap_err();
        assert!(e.to_string().contains("module_count"), "{e}");
    }

    #[test]
    fn serde_round_trip() {
        let b = pb25();
        let back: BatteryModule =
            serde_yaml::from_str(&serde_yaml::to_string(&b).unwrap()).unwrap();
        assert_eq!(b, back);
    }
}
