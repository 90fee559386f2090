//! Tests of the engine: the running unit, its map, the thermal model and the catalyst.

mod unit {
    use crate::powertrain::engine::*;
    use std::path::Path;

    fn unit(tau: f64) -> EngineUnit {
        let e = crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap();
        let c = crate::map_file::load::<crate::powertrain::engine::catalyst::CatalystMap>(
            "ex_si_cc",
            Path::new("."),
        )
        .unwrap();
        EngineUnit::new(e, &c, &ThermalSpec::default(), 84.0, tau)
    }

    #[test]
    fn idle_fuel_is_the_lowest_torque_column_per_revolution() {
        // Truth: fc_si41_emis fuel_g_per_s[0][0] = 635.7 g/kWh × 0.7106 kW / 3600 at 104.5 rad/s, 6.8 N·m.
        let u = unit(0.0);
        let at_grid = 635.7 * (6.8 * 104.5 / 1000.0) / 3600.0;
        let (fuel, _) = u.rates(84.0, 700.0 / 84.0);
        // 8.33 N·m lies between the 6.8 and 13.6 N·m columns (bsfc 635.7 both): g/s linear in torque.
        let want = at_grid * (700.0 / 84.0) / 6.8 * 84.0 / 104.5;
        assert!((fuel - want).abs() < 1e-9, "{fuel} vs {want}");
        assert!((fuel - 635.7 * 0.7 / 3600.0).abs() < 1e-9);
        let (f0, _) = u.rates(84.0, 0.0);
        assert!((f0 - at_grid * 84.0 / 104.5).abs() < 1e-12);
    }

    #[test]
    fn fuel_is_cut_when_motored_above_idle_but_not_at_idle() {
        let mut u = unit(0.0);
        let op = u.run(1.0, 300.0, -10.0);
        assert_eq!(op.fuel_g_per_s, 0.0);
        assert_eq!(op.engine_out_g_per_s, PerSpecies::ZERO);
        assert_eq!(op.torque_n_m, -10.0);
        let op = u.run(1.0, 84.0, 0.0);
        assert!(op.fuel_g_per_s > 0.09);
        // Demand beyond wide-open throttle: delivered at the limit, the rest is a deficit.
        let op = u.run(1.0, 364.1, 100.0);
        assert_eq!(op.torque_n_m, 80.9);
        assert!((op.deficit_j - (100.0 - 80.9) * 364.1).abs() < 1e-9);
        // Below closed throttle: held at closed throttle, no deficit (the brakes take the rest).
        let op = u.run(1.0, 364.1, -500.0);
        assert!((op.torque_n_m - u.map().closed_throttle_torque_n_m(364.1)).abs() < 1e-12);
        assert_eq!(op.deficit_j, 0.0);
    }

    #[test]
    fn lagged_response_deficit_is_the_analytic_integral() {
        let mut u = unit(0.2);
        u.run(1.0, 200.0, 0.0);
        let mut deficit = 0.0;
        for _ in 0..100 {
            deficit += u.run(0.01, 200.0, 40.0).deficit_j;
        }
        let want = 40.0 * 0.2 * (1.0 - (-5.0f64).exp()) * 200.0;
        assert!((deficit - want).abs() < 1e-9 * want, "{deficit} vs {want}");
        let off = u.off(1.0);
        assert!(!off.on && off.fuel_g_per_s == 0.0);
    }
}

mod map {
    use crate::map_file::{builtin, parse};
    use crate::powertrain::engine::map::*;
    use crate::powertrain::engine::species::Species;
    use crate::resources::ResourceKind;
    use std::path::Path;

    fn geo() -> EngineMap {
        crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap()
    }

    fn raw_geo() -> RawEngineMap {
        serde_yaml::from_str(builtin(ResourceKind::Engine, "fc_si41_emis").unwrap()).unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn torque_range_is_the_two_curves() {
        let e = crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            std::path::Path::new("."),
        )
        .unwrap();
        for w in [0.0, 84.0, 104.5, 130.0, 364.1, 596.9, 700.0] {
            let (lo, hi) = e.torque_range_n_m(w);
            assert_eq!(lo.to_bits(), e.closed_throttle_torque_n_m(w).to_bits());
            assert_eq!(hi.to_bits(), e.torque_max_n_m(w).to_bits());
        }
    }

    #[test]
    fn g_per_kwh_converts_to_g_per_s_as_advisor_at_grid_points() {
        // Truth: reference/advisor/fc_si41_emis.yaml. `data` gives the g/kWh literal, `derived` the g/s
        // ADVISOR's formula yields (rounded there to 5-6 digits).
        let e = geo();
        let cases: [(usize, usize, f64, f64); 5] = [
            // (row, col, bsfc g/kWh, fuel g/s)
            (0, 0, 635.7, 0.12548), // 104.5 rad/s, 6.8 N·m: the lowest-torque column
            (1, 0, 678.4, 0.19119), // 149.2 rad/s, 6.8 N·m
            (3, 4, 301.4, 0.82772), // 292.5 rad/s, 33.8 N·m
            (8, 11, 340.2, 4.59153), // 596.9 rad/s, 81.4 N·m: the far corner
            (4, 7, 247.9, 1.35892), // 364.1 rad/s, 54.2 N·m: best bsfc region
        ];
        let speed = e.speed_axis_rad_per_s();
        let torque = e.torque_axis_n_m();
        for (i, j, bsfc, gps) in cases {
            assert_eq!(e.fuel_map_g_per_kwh().at(i, j), bsfc, "bsfc[{i}][{j}]");
            assert!(
                rel(e.fuel_map_g_per_s().at(i, j), gps) < 5e-5,
                "fuel[{i}][{j}]"
            );
            assert_eq!(
                e.fuel_g_per_s(speed[i], torque[j]),
                e.fuel_map_g_per_s().at(i, j)
            );
        }
        // The low-torque point by hand: 635.7 g/kWh × (6.8 N·m × 104.5 rad/s = 0.7106 kW) / 3600.
        assert!((e.fuel_g_per_s(104.5, 6.8) - 635.7 * 0.7106 / 3600.0).abs() < 1e-12);
        // Emissions, reference `derived` hc/co/nox_g_per_s.
        assert!(rel(e.emission_g_per_s(Species::Hc, 104.5, 6.8), 0.00227) < 1e-3);
        assert!(rel(e.emission_g_per_s(Species::Co, 220.9, 74.6), 1.295444) < 1e-5);
        assert!(rel(e.emission_g_per_s(Species::Nox, 596.9, 81.4), 0.099875) < 1e-5);
        assert_eq!(e.emission_g_per_kwh(Species::Nox, 507.4, 6.8), 28.7);
    }

    #[test]
    fn curves_thermal_and_exhaust_match_the_reference() {
        // Truth: reference/advisor/fc_si41_emis.yaml (`data` and `derived`).
        let e = geo();
        assert_eq!(e.torque_max_n_m(104.5), 61.0);
        assert_eq!(e.torque_max_n_m(364.1), 80.9);
        assert!((e.closed_throttle_torque_n_m(104.5) - -9.399).abs() < 1e-3);
        assert!((e.closed_throttle_torque_n_m(596.9) - -79.277).abs() < 1e-3);
        assert!((e.max_power_w() - 41_007.0).abs() < 1.0); // max_power_kW 41.007
        assert!((e.mass_kg() - 131.22).abs() < 0.01); // mass_kg_total
        assert!((e.exterior_surface_area_m2() - 0.1651).abs() < 1e-4);
        assert!((e.brake_efficiency(104.5, 6.8) - 0.1329).abs() < 1e-4);
        assert!((e.brake_efficiency(364.1, 54.2) - 0.3409).abs() < 1e-4);
        // engine_out_exhaust_temp_C[0][0] and [8][11]
        assert!((e.exhaust_temperature_c(104.5, 6.8) - 895.3).abs() < 0.06);
        assert!((e.exhaust_temperature_c(596.9, 81.4) - 589.1).abs() < 0.06);
        assert_eq!(e.thermal().thermostat_c, 96.0);
        assert_eq!(e.inertia_kg_m2(), 0.1);
        assert_eq!(e.fuel_lower_heating_value_j_per_g(), 42600.0);
        assert_eq!(e.fuel_density_g_per_l(), 749.0);
    }

    #[test]
    fn lookup_between_grid_points_is_bilinear() {
        // Corners from reference/advisor/fc_si41_emis.yaml `derived.fuel_g_per_s`, rows 2-3
        // (220.9, 292.5 rad/s), columns 2-3 (20.4, 27.2 N·m).
        let (z00, z01, z10, z11) = (0.51022, 0.58432, 0.82925, 0.95627);
        let (w, t) = (250.0, 25.0);
        let tx = (w - 220.9) / (292.5 - 220.9);
        let ty = (t - 20.4) / (27.2 - 20.4);
        let want = (1.0 - tx) * ((1.0 - ty) * z00 + ty * z01) + tx * ((1.0 - ty) * z10 + ty * z11);
        let got = geo().fuel_g_per_s(w, t);
        assert!((got - want).abs() < 2e-5, "{got} vs {want}");
        // And the g/kWh map, corners from `data.bsfc_g_per_kWh`.
        let (b00, b01, b10, b11) = (407.6, 350.1, 500.3, 432.7);
        let want = (1.0 - tx) * ((1.0 - ty) * b00 + ty * b01) + tx * ((1.0 - ty) * b10 + ty * b11);
        assert!((geo().fuel_g_per_kwh(w, t) - want).abs() < 1e-9);
    }

    #[test]
    fn lookups_hold_the_edge_value_outside_the_grid() {
        let e = geo();
        // Below the lowest torque (6.8 N·m) and speed (104.5 rad/s), e.g. idle at 84 rad/s.
        assert_eq!(e.fuel_g_per_s(84.0, 0.0), e.fuel_map_g_per_s().at(0, 0));
        assert_eq!(
            e.fuel_g_per_s(1000.0, 200.0),
            e.fuel_map_g_per_s().at(8, 11)
        );
        assert_eq!(e.torque_max_n_m(0.0), 61.0);
    }

    #[test]
    fn stored_rate_maps_equal_the_derived_ones_and_may_be_omitted() {
        let mut raw = raw_geo();
        let stored = EngineMap::new(raw.clone()).unwrap();
        raw.fuel_g_per_s = None;
        raw.hc_g_per_s = None;
        raw.co_g_per_s = None;
        raw.nox_g_per_s = None;
        let derived = EngineMap::new(raw).unwrap();
        assert_eq!(stored, derived);
    }

    #[test]
    fn inconsistent_rate_map_is_refused() {
        let mut raw = raw_geo();
        raw.co_g_per_s.as_mut().unwrap()[2][5] *= 1.01;
        let e = EngineMap::new(raw).unwrap_err();
        assert_eq!(e.field, "co_g_per_s[2][5]");
        assert!(e.message.contains("co_g_per_kwh[2][5]"), "{}", e.message);
    }

    #[test]
    fn bad_input_is_refused_naming_the_field() {
        let mut raw = raw_geo();
        raw.speed_rad_per_s.swap(3, 4);
        let e = EngineMap::new(raw).unwrap_err();
        assert_eq!(e.field, "speed_rad_per_s[4]");
        assert!(e.message.contains("strictly increasing"));

        let mut raw = raw_geo();
        raw.hc_g_per_kwh[1][2] = f64::NAN;
        assert_eq!(EngineMap::new(raw).unwrap_err().field, "hc_g_per_kwh[1][2]");

        let mut raw = raw_geo();
        raw.fuel_g_per_kwh[4].pop();
        assert_eq!(EngineMap::new(raw).unwrap_err().field, "fuel_g_per_kwh[4]");

        let mut raw = raw_geo();
        raw.nox_g_per_kwh[0][0] = -1.0;
        let e = EngineMap::new(raw).unwrap_err();
        assert_eq!(e.field, "nox_g_per_kwh[0][0]");
        assert!(e.message.contains("[0, inf)"));

        let mut raw = raw_geo();
        raw.torque_max_n_m.pop();
        assert_eq!(EngineMap::new(raw).unwrap_err().field, "torque_max_n_m");

        let mut raw = raw_geo();
        raw.torque_max_n_m[2] = 90.0;
        let e = EngineMap::new(raw).unwrap_err();
        assert_eq!(e.field, "torque_max_n_m[2]");
        assert!(e.message.contains("81.4"), "{}", e.message);

        let mut raw = raw_geo();
        raw.closed_throttle_torque_n_m[0] = 5.0;
        assert_eq!(
            EngineMap::new(raw).unwrap_err().field,
            "closed_throttle_torque_n_m[0]"
        );

        let mut raw = raw_geo();
        raw.thermal.engine_emissivity = -0.8;
        assert_eq!(
            EngineMap::new(raw).unwrap_err().field,
            "thermal.engine_emissivity"
        );

        let mut raw = raw_geo();
        raw.exhaust.air_fuel_ratio = 0.0;
        assert_eq!(
            EngineMap::new(raw).unwrap_err().field,
            "exhaust.air_fuel_ratio"
        );
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = builtin(ResourceKind::Engine, "fc_si41_emis")
            .unwrap()
            .replace("inertia_kg_m2: 0.1", "inertia_kg_m2: 0.1\nidle_rpm: 800");
        let e = parse::<EngineMap>(&text, "e.yaml").unwrap_err();
        assert!(e.to_string().contains("idle_rpm"), "{e}");
    }

    #[test]
    fn scaled_engine_reaches_the_target_power_at_the_same_speeds() {
        let e = geo();
        let s = e.scaled_to_max_power(60_000.0).unwrap();
        assert!((s.max_power_w() - 60_000.0).abs() < 1e-6);
        let k = 60_000.0 / e.max_power_w();
        assert_eq!(s.speed_axis_rad_per_s(), e.speed_axis_rad_per_s());
        assert!((s.torque_max_n_m(364.1) - 80.9 * k).abs() < 1e-9);
        // Same g/kWh at the scaled torque, so g/s × k.
        assert_eq!(
            s.fuel_g_per_kwh(292.5, 33.8 * k),
            e.fuel_g_per_kwh(292.5, 33.8)
        );
        assert!(
            rel(
                s.fuel_g_per_s(292.5, 33.8 * k),
                e.fuel_g_per_s(292.5, 33.8) * k
            ) < 1e-12
        );
        assert!(rel(s.mass_kg(), e.mass_kg() * k) < 1e-12);
        assert!((s.inertia_kg_m2() - 0.1 * k).abs() < 1e-12);
        // Exhaust temperature does not change with size.
        assert!(
            (s.exhaust_temperature_c(292.5, 33.8 * k) - e.exhaust_temperature_c(292.5, 33.8)).abs()
                < 1e-9
        );
        assert!(s
            .info()
            .notes()
            .last()
            .unwrap()
            .contains("scaled by torque"));
        assert_eq!(e.scaled_by_torque(0.0).unwrap_err().field, "torque_scale");
        assert_eq!(
            e.scaled_to_max_power(f64::NAN).unwrap_err().field,
            "max_power_w"
        );
    }

    #[test]
    fn serde_round_trip() {
        let e = geo();
        let text = serde_yaml::to_string(&e).unwrap();
        let back: EngineMap = serde_yaml::from_str(&text).unwrap();
        assert_eq!(e, back);
    }
}

mod thermal {
    use crate::powertrain::engine::catalyst::CatalystMap;
    use crate::powertrain::engine::map::EngineMap;
    use crate::powertrain::engine::species::{PerSpecies, Species};
    use crate::powertrain::engine::thermal::*;
    use std::path::Path;

    fn geo() -> EngineMap {
        crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap()
    }

    fn cc() -> CatalystMap {
        crate::map_file::load::<crate::powertrain::engine::catalyst::CatalystMap>(
            "ex_si_cc",
            Path::new("."),
        )
        .unwrap()
    }

    fn model(spec: &ThermalSpec) -> ThermalModel {
        ThermalModel::new(&geo(), &cc(), spec)
    }

    fn eo(e: &EngineMap, w: f64, t: f64) -> PerSpecies {
        PerSpecies::from_fn(|s| e.emission_g_per_s(s, w, t))
    }

    /// Truth: C = bare mass × c_p, G = series conductances, from the file, written out here.
    #[test]
    fn constants_follow_the_files() {
        let m = model(&ThermalSpec::default());
        let e = geo();
        assert!((e.base_mass_kg() - 1.8 * 41.007).abs() < 0.05);
        assert!((m.engine_heat_capacity_j_per_k - 1.8 * 41.007 * 500.0).abs() < 30.0);
        let g = 1.0 / (1.0 / 500.0 + 1.0 / 500.0 + 1.0 / 10.0);
        assert!((m.engine_loss_w_per_k - g).abs() < 1e-12);
        let s = 41.007 / 144.0;
        let c_cat = s * (2.2 * 1070.0 + 2.3 * 460.0);
        assert!((m.catalyst_heat_capacity_j_per_k - c_cat).abs() < 1.0);
        assert_eq!(m.catalyst_loss_w_per_k, 1.2);
        // Light-off at 50 % of 0.85 on 240 → 310 °C (0 → 0.51).
        let t_lo = 240.0 + 70.0 * 0.425 / 0.51;
        assert!((m.light_off_temp_c().unwrap() - t_lo).abs() < 1e-9);
        assert_eq!(m.hot_catalyst_temp_c(), 550.0);
    }

    /// The model's exhaust heat split reproduces the engine map's exhaust temperature at grid points.
    #[test]
    fn exhaust_heat_matches_the_engine_exhaust_map_at_grid_points() {
        let e = geo();
        let m = model(&ThermalSpec::default());
        for &w in e.speed_axis_rad_per_s() {
            for &t in e.torque_axis_n_m() {
                let fuel = e.fuel_g_per_s(w, t);
                let (_, q_ex) = m.heat_split_w(w, t, fuel);
                let mcp = e.exhaust_mass_flow_g_per_s(w, t) / 1000.0 * 1089.0;
                let t_ex = e.exhaust_temperature_c(w, t);
                assert!(
                    (q_ex - mcp * (t_ex - 20.0)).abs() < 1e-9 * q_ex.max(1.0),
                    "{w} {t}"
                );
            }
        }
    }

    /// Truth: the analytic solution of C dT/dt = Q − G (T − T_a) for constant input, constants from the
    /// engine map's own exhaust functions (not the model's split).
    #[test]
    fn exact_update_matches_the_analytic_solution() {
        let e = geo();
        let (w, t) = (220.9, 20.4);
        let spec = ThermalSpec {
            exotherm: false,
            ..ThermalSpec::default()
        };
        let mut m = model(&spec);
        let fuel = e.fuel_g_per_s(w, t);
        let mcp = e.exhaust_mass_flow_g_per_s(w, t) / 1000.0 * 1089.0;
        let t_ex = e.exhaust_temperature_c(w, t);
        let q_eng = fuel * 42_600.0 - t * w - mcp * (t_ex - 20.0);
        let (ce, ge) = (m.engine_heat_capacity_j_per_k, m.engine_loss_w_per_k);
        let (cc_, gc) = (m.catalyst_heat_capacity_j_per_k, 1.2);
        let te_eq = 20.0 + q_eng / ge;
        let g_cat = 0.9 * mcp + gc;
        let tc_eq = (0.9 * mcp * t_ex + gc * 20.0) / g_cat;
        // Uneven steps, all below the thermostat (engine reaches ~83 °C in 250 s at 10.7 kW).
        let steps = [0.001, 0.37, 2.5, 0.01, 7.0, 13.3, 1.0];
        let mut time = 0.0;
        let mut k = 0;
        while time < 250.0 {
            let dt = steps[k % steps.len()];
            k += 1;
            m.step(dt, true, w, t, fuel, PerSpecies::ZERO);
            time += dt;
            let te = te_eq + (20.0 - te_eq) * (-time * ge / ce).exp();
            let tc = tc_eq + (20.0 - tc_eq) * (-time * g_cat / cc_).exp();
            assert!((m.engine_temp_c() - te).abs() < 1e-9, "{time}");
            assert!((m.catalyst_temp_c() - tc).abs() < 1e-9, "{time}");
        }
        assert!(m.engine_temp_c() < 96.0 && m.engine_temp_c() > 50.0);
        // And a single step over the whole time lands on the same curve.
        let mut one = model(&spec);
        one.step(time, true, w, t, fuel, PerSpecies::ZERO);
        assert!((one.engine_temp_c() - m.engine_temp_c()).abs() < 1e-9);
        assert!((one.catalyst_temp_c() - m.catalyst_temp_c()).abs() < 1e-9);
    }

    /// Heat in − heat out = C ΔT for each node; the loss integrated by the trapezoid rule on a 10 ms grid.
    #[test]
    fn energy_balance_of_each_node() {
        let e = geo();
        let (w, t) = (292.5, 33.8);
        let spec = ThermalSpec {
            exotherm: false,
            ..ThermalSpec::default()
        };
        let mut m = model(&spec);
        let fuel = e.fuel_g_per_s(w, t);
        let mcp = e.exhaust_mass_flow_g_per_s(w, t) / 1000.0 * 1089.0;
        let t_ex = e.exhaust_temperature_c(w, t);
        let q_eng = fuel * 42_600.0 - t * w - mcp * (t_ex - 20.0);
        let dt = 0.01;
        let n = 15_000; // 150 s, below the thermostat
        let (mut loss_e, mut net_c) = (0.0, 0.0);
        let (mut te0, mut tc0) = (m.engine_temp_c(), m.catalyst_temp_c());
        for _ in 0..n {
            m.step(dt, true, w, t, fuel, PerSpecies::ZERO);
            let (te1, tc1) = (m.engine_temp_c(), m.catalyst_temp_c());
            loss_e += 0.5 * dt * m.engine_loss_w_per_k * ((te0 - 20.0) + (te1 - 20.0));
            let flow = |tc: f64| 0.9 * mcp * (t_ex - tc) - 1.2 * (tc - 20.0);
            net_c += 0.5 * dt * (flow(tc0) + flow(tc1));
            (te0, tc0) = (te1, tc1);
        }
        let time = dt * n as f64;
        let de = m.engine_heat_capacity_j_per_k * (m.engine_temp_c() - 20.0);
        let rel = (q_eng * time - loss_e - de).abs() / de;
        assert!(rel < 1e-6, "engine {rel}");
        let dc = m.catalyst_heat_capacity_j_per_k * (m.catalyst_temp_c() - 20.0);
        let rel = (net_c - dc).abs() / dc;
        assert!(rel < 1e-5, "catalyst {rel}");
        assert!(m.engine_temp_c() < 96.0);
    }

    /// An ECE-15-like urban sequence: idle, accelerations, cruises, decelerations (fuel cut: torque < 0,
    /// fuel 0), engine off for a while in the fourth repetition. One point per second.
    fn ece_like() -> Vec<(bool, f64, f64)> {
        let mut v = Vec::new();
        let mut push = |n: usize, on: bool, w: f64, t: f64| v.extend((0..n).map(|_| (on, w, t)));
        for rep in 0..4 {
            push(11, true, 84.0, 0.0);
            push(4, true, 200.0, 40.0);
            push(8, true, 160.0, 12.0);
            push(5, true, 150.0, -8.0);
            push(21, true, 84.0, 0.0);
            push(12, true, 230.0, 45.0);
            push(24, true, 250.0, 18.0);
            push(11, true, 200.0, -10.0);
            push(21, true, 84.0, 0.0);
            push(26, true, 260.0, 50.0);
            push(12, true, 300.0, 25.0);
            push(8, true, 250.0, 10.0);
            push(13, true, 260.0, 22.0);
            push(12, true, 220.0, -12.0);
            push(7, rep != 3, 84.0, 0.0);
            if rep == 3 {
                push(120, false, 0.0, 0.0);
            }
        }
        v
    }

    fn fuel_at(e: &EngineMap, on: bool, w: f64, t: f64) -> f64 {
        if !on || t < 0.0 {
            0.0
        } else {
            e.fuel_g_per_s(w, t)
        }
    }

    fn run(spec: &ThermalSpec, dt: f64, seq: &[(bool, f64, f64)]) -> (ThermalModel, [f64; 3]) {
        let e = geo();
        let mut m = ThermalModel::new(&e, &cc(), spec);
        let n = (1.0 / dt).round() as usize;
        let mut mass = [0.0; 3];
        for &(on, w, t) in seq {
            let fuel = fuel_at(&e, on, w, t);
            let out = if fuel > 0.0 {
                eo(&e, w, t)
            } else {
                PerSpecies::ZERO
            };
            for _ in 0..n {
                let s = m.step(dt, on, w, t, fuel, out);
                for (acc, (_, rate)) in mass.iter_mut().zip(s.tailpipe_g_per_s.iter()) {
                    *acc += rate * dt;
                }
            }
        }
        (m, mass)
    }

    #[test]
    fn one_ms_and_one_s_steps_agree_over_an_ece_like_sequence() {
        let seq = ece_like();
        let spec = ThermalSpec::default();
        let (fine, m_fine) = run(&spec, 0.001, &seq);
        let (coarse, m_coarse) = run(&spec, 1.0, &seq);
        let de = (fine.engine_temp_c() - coarse.engine_temp_c()).abs();
        let dc = (fine.catalyst_temp_c() - coarse.catalyst_temp_c()).abs();
        assert!(de < 0.05, "engine {de} K");
        assert!(dc < 1.0, "catalyst {dc} K");
        let (lf, lc) = (
            fine.light_off_time_s().unwrap(),
            coarse.light_off_time_s().unwrap(),
        );
        assert!((lf - lc).abs() < 1.0, "light-off {lf} vs {lc} s");
        for i in 0..3 {
            let rel = (m_fine[i] - m_coarse[i]).abs() / m_fine[i];
            assert!(
                rel < 0.02,
                "species {i}: {} vs {} g",
                m_fine[i],
                m_coarse[i]
            );
        }
        assert!((fine.time_s() - coarse.time_s()).abs() < 1e-6);
    }

    /// Full nonlinear model (thermostat kink, exotherm with conversion(T)) at 1 s against an independent RK4
    /// of the same ODEs at 1 ms, at a constant high load through the thermostat.
    #[test]
    fn agrees_with_an_rk4_integration_of_the_odes() {
        let e = geo();
        let c = cc();
        let (w, t) = (364.1, 54.2);
        let fuel = e.fuel_g_per_s(w, t);
        let out = eo(&e, w, t);
        let mut m = model(&ThermalSpec::default());
        let (ce, ge, gt) = (
            m.engine_heat_capacity_j_per_k,
            m.engine_loss_w_per_k,
            m.thermostat_w_per_k,
        );
        let cc_ = m.catalyst_heat_capacity_j_per_k;
        let mcp = e.exhaust_mass_flow_g_per_s(w, t) / 1000.0 * 1089.0;
        let t_ex = e.exhaust_temperature_c(w, t);
        let q_eng = fuel * 42_600.0 - t * w - mcp * (t_ex - 20.0);
        let f = |y: [f64; 2]| -> [f64; 2] {
            let th = if y[0] > 96.0 { gt * (y[0] - 96.0) } else { 0.0 };
            let dte = (q_eng - ge * (y[0] - 20.0) - th) / ce;
            let qx = out[Species::Hc] * c.conversion(Species::Hc, y[1]) * 42_600.0
                + out[Species::Co] * c.conversion(Species::Co, y[1]) * 10_100.0;
            let dtc = (0.9 * mcp * (t_ex - y[1]) - 1.2 * (y[1] - 20.0) + qx) / cc_;
            [dte, dtc]
        };
        let h = 0.0002; // well below τ ≈ 0.18 s above the thermostat
        let mut y = [20.0, 20.0];
        for sec in 1..=900 {
            for _ in 0..(1.0 / h) as usize {
                let k1 = f(y);
                let k2 = f([y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]]);
                let k3 = f([y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]]);
                let k4 = f([y[0] + h * k3[0], y[1] + h * k3[1]]);
                for i in 0..2 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            m.step(1.0, true, w, t, fuel, out);
            assert!((m.engine_temp_c() - y[0]).abs() < 0.05, "{sec} s engine");
            assert!((m.catalyst_temp_c() - y[1]).abs() < 3.0, "{sec} s catalyst");
        }
        assert!(y[0] > 95.9 && y[0] < 96.0 + THERMOSTAT_OFFSET_K);
    }

    /// Plausibility (from general knowledge of the literature, not a specific data set): close-coupled
    /// three-way catalysts of 1990s-2000s SI cars reach HC light-off roughly 20-90 s into a cold FTP/NEDC
    /// without special heating strategies, underfloor converters roughly 60-200 s. The window asserted here is
    /// 20-120 s at a steady urban load and 30-200 s on the idle-heavy ECE-like sequence.
    #[test]
    fn cold_start_lights_off_at_a_plausible_time() {
        let e = geo();
        // Steady urban load: 2000 rpm (209 rad/s), 20 N·m ≈ 4.2 kW brake.
        let (w, t) = (209.4, 20.0);
        let fuel = e.fuel_g_per_s(w, t);
        let mut m = model(&ThermalSpec::default());
        let s0 = m.step(0.1, true, w, t, fuel, eo(&e, w, t));
        // HC and CO convert nothing cold; the file's NOx curve rises linearly from 0 at 0 °C.
        assert_eq!(s0.conversion[Species::Hc], 0.0);
        assert_eq!(s0.conversion[Species::Co], 0.0);
        assert!(s0.conversion[Species::Nox] < 0.01);
        for _ in 0..3000 {
            m.step(0.1, true, w, t, fuel, eo(&e, w, t));
        }
        let lo = m.light_off_time_s().unwrap();
        assert!((20.0..120.0).contains(&lo), "steady urban light-off {lo} s");
        // The ECE-like sequence (idle-heavy) lights off later but within the first ECE cycle or so.
        let (ece, _) = run(&ThermalSpec::default(), 1.0, &ece_like());
        let lo_ece = ece.light_off_time_s().unwrap();
        assert!(
            (30.0..200.0).contains(&lo_ece),
            "ECE-like light-off {lo_ece} s"
        );
        assert!(lo_ece > lo);
        // Without the exotherm, later.
        let spec = ThermalSpec {
            exotherm: false,
            ..ThermalSpec::default()
        };
        let mut cold = model(&spec);
        for _ in 0..3000 {
            cold.step(0.1, true, w, t, fuel, eo(&e, w, t));
        }
        assert!(cold.light_off_time_s().unwrap() > lo);
    }

    #[test]
    fn hot_start_converts_at_its_maximum_from_the_start() {
        let e = geo();
        let spec = ThermalSpec {
            start: StartCondition::Hot,
            ..ThermalSpec::default()
        };
        let mut m = model(&spec);
        assert_eq!(m.engine_temp_c(), 96.0);
        assert_eq!(m.catalyst_temp_c(), 550.0);
        assert_eq!(m.light_off_time_s(), Some(0.0));
        let max = [0.85, 0.95, 0.91];
        for &(on, w, t) in ece_like().iter().take(780) {
            let fuel = fuel_at(&e, on, w, t);
            let s = m.step(1.0, on, w, t, fuel, eo(&e, w, t));
            for ((_, got), want) in s.conversion.iter().zip(max) {
                assert!((got - want).abs() < 1e-12, "{:?}", s);
            }
            assert!((m.engine_temp_c() - 96.0).abs() < THERMOSTAT_OFFSET_K + 1e-9);
        }
    }

    #[test]
    fn tailpipe_is_engine_out_times_one_minus_conversion() {
        let e = geo();
        let c = cc();
        let mut m = model(&ThermalSpec::default());
        let (w, t) = (260.0, 30.0);
        let out = eo(&e, w, t);
        for _ in 0..400 {
            let t_start = m.catalyst_temp_c();
            let s = m.step(0.5, true, w, t, e.fuel_g_per_s(w, t), out);
            for sp in Species::ALL {
                assert_eq!(s.conversion[sp], c.conversion(sp, t_start));
                assert_eq!(s.tailpipe_g_per_s[sp], out[sp] * (1.0 - s.conversion[sp]));
            }
        }
        assert!(m.catalyst_temp_c() > 550.0);
    }

    #[test]
    fn engine_settles_at_the_thermostat_under_sustained_load_and_cools_when_off() {
        let e = geo();
        let mut m = model(&ThermalSpec::default());
        let (w, t) = (292.5, 40.6);
        let fuel = e.fuel_g_per_s(w, t);
        let mut t_reach = None;
        for k in 0..3600 {
            m.step(1.0, true, w, t, fuel, PerSpecies::ZERO);
            if t_reach.is_none() && m.engine_temp_c() >= 95.0 {
                t_reach = Some(k);
            }
        }
        let te = m.engine_temp_c();
        assert!((96.0..96.0 + THERMOSTAT_OFFSET_K).contains(&te), "{te}");
        let t_reach = t_reach.unwrap();
        assert!((120..900).contains(&t_reach), "warm-up {t_reach} s");
        // Full load anywhere on the map stays within the offset.
        let (w, t) = (596.9, 68.7);
        for _ in 0..600 {
            m.step(1.0, true, w, t, e.fuel_g_per_s(w, t), PerSpecies::ZERO);
        }
        assert!((m.engine_temp_c() - 96.0).abs() < THERMOSTAT_OFFSET_K);
        // Engine off: both nodes cool towards ambient, exactly exponentially below the thermostat.
        let tc0 = m.catalyst_temp_c();
        m.step(3600.0, false, 0.0, 0.0, 0.0, PerSpecies::ZERO);
        assert!(m.engine_temp_c() < 96.0 && m.engine_temp_c() > 20.0);
        let tau_c = m.catalyst_heat_capacity_j_per_k / 1.2;
        let want = 20.0 + (tc0 - 20.0) * (-3600.0 / tau_c).exp();
        assert!((m.catalyst_temp_c() - want).abs() < 1e-6);
    }

    #[test]
    fn bad_inputs_do_not_poison_the_state() {
        let mut m = model(&ThermalSpec::default());
        let s = m.step(
            f64::NAN,
            true,
            f64::NAN,
            f64::INFINITY,
            -1.0,
            PerSpecies::from([f64::NAN, 0.0, 0.0]),
        );
        assert!(s.engine_temp_c.is_finite() && s.catalyst_temp_c.is_finite());
        m.step(-1.0, true, 200.0, 20.0, 0.3, PerSpecies::ZERO);
        m.step(1.0, true, 200.0, 20.0, 0.3, PerSpecies::from([f64::NAN; 3]));
        assert_eq!(m.time_s(), 1.0);
        assert!(m.engine_temp_c().is_finite() && m.catalyst_temp_c().is_finite());
    }

    #[test]
    fn validate_rejects_bad_ambient_and_effectiveness() {
        assert!(ThermalSpec::default().validate().is_ok());
        for bad in [-41.0, 50.5, f64::NAN, f64::INFINITY] {
            let s = ThermalSpec {
                ambient_c: bad,
                ..ThermalSpec::default()
            };
            let err = s.validate().unwrap_err();
            assert_eq!(err.field, "ambient_c");
            assert!(err.message.contains("[-40, 50]"), "{}", err.message);
        }
        for bad in [0.0, 1.1, f64::NAN] {
            let s = ThermalSpec {
                catalyst_effectiveness: bad,
                ..ThermalSpec::default()
            };
            assert_eq!(s.validate().unwrap_err().field, "catalyst_effectiveness");
        }
    }

    #[test]
    fn spec_yaml_defaults_and_unknown_keys() {
        let s: ThermalSpec = serde_yaml::from_str("{}").unwrap();
        assert_eq!(s, ThermalSpec::default());
        let s: ThermalSpec = serde_yaml::from_str("start: hot\nambient_c: -7\n").unwrap();
        assert_eq!(s.start, StartCondition::Hot);
        assert_eq!(s.ambient_c, -7.0);
        assert!(serde_yaml::from_str::<ThermalSpec>("ambient: 3\n").is_err());
        let m = model(&s);
        assert_eq!(m.catalyst_temp_c(), 550.0);
    }
}

mod catalyst {
    use crate::map_file::{builtin, parse};
    use crate::powertrain::engine::catalyst::*;
    use crate::powertrain::engine::species::Species;
    use crate::resources::ResourceKind;
    use std::path::Path;

    fn cc() -> CatalystMap {
        crate::map_file::load::<crate::powertrain::engine::catalyst::CatalystMap>(
            "ex_si_cc",
            Path::new("."),
        )
        .unwrap()
    }

    fn raw_cc() -> RawCatalystMap {
        serde_yaml::from_str(builtin(ResourceKind::Catalyst, "ex_si_cc").unwrap()).unwrap()
    }

    #[test]
    fn conversion_matches_the_reference_at_breakpoints() {
        // Truth: reference/advisor/ex_si_cc.yaml, data.*_conversion (shape × multiplier).
        let c = cc();
        assert_eq!(c.conversion(Species::Hc, 240.0), 0.0);
        assert!((c.conversion(Species::Hc, 310.0) - 0.51).abs() < 1e-12);
        assert!((c.conversion(Species::Co, 240.0) - 0.456).abs() < 1e-12);
        assert!((c.conversion(Species::Co, 415.0) - 0.8835).abs() < 1e-12);
        assert!((c.conversion(Species::Nox, 220.0) - 0.0819).abs() < 1e-12);
        assert!((c.conversion(Species::Nox, 1200.0) - 0.91).abs() < 1e-12);
        assert_eq!(c.breakthrough_limit_g_per_s(Species::Co), 17.0);
        assert_eq!(c.thermal().specific_heat_j_per_kg_k.monolith, 1070.0);
    }

    #[test]
    fn conversion_is_linear_between_breakpoints_and_clamped_outside() {
        // CO: 0.456 at 240 °C, 0.779 at 310 °C (reference data.co_conversion).
        let c = cc();
        let want = 0.456 + (275.0 - 240.0) / (310.0 - 240.0) * (0.779 - 0.456);
        assert!((c.conversion(Species::Co, 275.0) - want).abs() < 1e-12);
        assert_eq!(c.conversion(Species::Hc, -100.0), 0.0);
        assert!((c.conversion(Species::Hc, 2000.0) - 0.85).abs() < 1e-12);
        assert!((c.tailpipe_g_per_s(Species::Hc, 0.02, 2000.0) - 0.02 * 0.15).abs() < 1e-12);
    }

    #[test]
    fn sizes_scale_with_the_engine_as_in_the_reference() {
        // Truth: reference/advisor/ex_si_cc.yaml `derived` for the 41.007 kW FC_SI41_emis.
        let c = cc();
        let p = 41_007.0;
        assert!((c.size_scale(p) - 0.28477).abs() < 1e-5);
        assert!((c.total_mass_kg(p) - 4.357).abs() < 1e-3);
        assert!((c.monolith_outer_area_m2(p) - 0.0431).abs() < 1e-4);
        // m2i_conductance_W_per_K at m2i_temp_C (-40, 97, 344, 1200); the reference rounds the area first.
        for (t, g) in [
            (-40.0, 5.2021),
            (97.0, 6.8335),
            (344.0, 8.4333),
            (1200.0, 9.6611),
        ] {
            let got = c.monolith_to_internal_conductance_w_per_k(t, p);
            assert!((got - g).abs() / g < 2e-4, "{t} °C: {got} vs {g}");
        }
    }

    #[test]
    fn bad_input_is_refused_naming_the_field() {
        let mut raw = raw_cc();
        raw.hc_conversion[4] = 1.2;
        let e = CatalystMap::new(raw).unwrap_err();
        assert_eq!(e.field, "hc_conversion[4]");
        assert!(e.message.contains("[0, 1]"));

        let mut raw = raw_cc();
        raw.nox_conversion[2] = -0.1;
        assert_eq!(
            CatalystMap::new(raw).unwrap_err().field,
            "nox_conversion[2]"
        );

        let mut raw = raw_cc();
        raw.temperature_c[3] = 100.0;
        assert_eq!(CatalystMap::new(raw).unwrap_err().field, "temperature_c[3]");

        let mut raw = raw_cc();
        raw.co_conversion.push(0.95);
        assert_eq!(CatalystMap::new(raw).unwrap_err().field, "co_conversion");

        let mut raw = raw_cc();
        raw.thermal.mass_kg.monolith = f64::NAN;
        assert_eq!(
            CatalystMap::new(raw).unwrap_err().field,
            "thermal.mass_kg.monolith"
        );

        let mut raw = raw_cc();
        raw.thermal.monolith_to_internal.mat_resistance_m2_k_per_w[1] = -1.0;
        assert_eq!(
            CatalystMap::new(raw).unwrap_err().field,
            "thermal.monolith_to_internal.mat_resistance_m2_k_per_w[1]"
        );

        let mut raw = raw_cc();
        raw.breakthrough_limit_g_per_s[Species::Nox] = 0.0;
        assert_eq!(
            CatalystMap::new(raw).unwrap_err().field,
            "breakthrough_limit_g_per_s.nox"
        );
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = builtin(ResourceKind::Catalyst, "ex_si_cc")
            .unwrap()
            .replace("  co: 17.0", "  co: 17.0\n  pm: 0.4");
        let e = parse::<CatalystMap>(&text, "c.yaml").unwrap_err();
        assert!(e.to_string().contains("pm"), "{e}");
    }

    #[test]
    fn serde_round_trip() {
        let c = cc();
        let back: CatalystMap = serde_yaml::from_str(&serde_yaml::to_string(&c).unwrap()).unwrap();
        assert_eq!(c, back);
    }
}
