//! Tests of the energy managers: the baseline, the fuzzy strategy and the optimal line.

mod baseline {
    use crate::powertrain::strategy::*;
    use std::path::Path;

    fn request(soc: f64, torque: f64) -> SplitRequest {
        SplitRequest {
            dt_s: 1.0,
            shaft_speed_rad_per_s: 200.0,
            shaft_torque_request_n_m: torque,
            soc,
            engine_torque_max_n_m: 75.0,
            motor_torque_max_n_m: 60.0,
            motor_torque_min_n_m: -60.0,
            vehicle_speed_m_per_s: 10.0,
            engine_was_on: false,
        }
    }

    #[test]
    fn baseline_sustains_charge_around_mid_band() {
        let mut s = BaselineStrategy::new(&BaselineSpec::default(), 61.0);
        assert_eq!(s.charge_torque_n_m(), 15.25);
        // At mid-band the engine makes the request.
        let d = s.decide(&request(0.65, 30.0));
        assert!(d.engine_on);
        assert!((d.engine_torque_n_m - 30.0).abs() < 1e-12);
        // At the bottom of the band it adds half the charging torque, at the top it gives half away.
        let d = s.decide(&request(0.6, 30.0));
        assert!((d.engine_torque_n_m - (30.0 + 0.5 * 15.25)).abs() < 1e-9);
        let d = s.decide(&request(0.7, 30.0));
        assert!((d.engine_torque_n_m - (30.0 - 0.5 * 15.25)).abs() < 1e-9);
        // Braking and coasting: engine off.
        assert!(!s.decide(&request(0.65, -20.0)).engine_on);
        assert!(!s.decide(&request(0.65, 0.0)).engine_on);
        // Never beyond the engine's maximum.
        assert_eq!(s.decide(&request(0.65, 200.0)).engine_torque_n_m, 75.0);
    }

    #[test]
    fn low_soc_latches_charging_until_mid_band() {
        let mut s = BaselineStrategy::new(&BaselineSpec::default(), 61.0);
        let d = s.decide(&request(0.55, 5.0));
        assert!(s.charging());
        assert!((d.engine_torque_n_m - 0.4 * 75.0).abs() < 1e-12);
        // Still latched inside the band below mid: even a zero request keeps the engine on.
        let d = s.decide(&request(0.62, 0.0));
        assert!(d.engine_on && s.charging());
        let d = s.decide(&request(0.651, 0.0));
        assert!(!d.engine_on && !s.charging());
    }

    #[test]
    fn strategy_spec_needs_one_key_and_defaults_to_fuzzy() {
        let s: StrategySpec = serde_yaml::from_str("baseline: {soc_low: 0.5}").unwrap();
        s.validate().unwrap();
        assert!(serde_yaml::from_str::<StrategySpec>("{}").is_err());
        let both = serde_yaml::from_str::<StrategySpec>("{baseline: {}, fuzzy: {}}").unwrap_err();
        assert!(both.to_string().contains("more than one"), "{both}");
        assert!(serde_yaml::from_str::<StrategySpec>("{fuzzy: {}, ecms: {}}").is_err());
        assert_eq!(
            serde_yaml::from_str::<StrategySpec>("ecms:").unwrap(),
            StrategySpec::Ecms(EcmsSpec::default())
        );
        assert_eq!(
            serde_yaml::from_str::<StrategySpec>("baseline:").unwrap(),
            StrategySpec::Baseline(BaselineSpec::default())
        );
        assert_eq!(
            serde_yaml::from_str::<StrategySpec>("fuzzy:").unwrap(),
            StrategySpec::default()
        );
        assert!(matches!(StrategySpec::default(), StrategySpec::Fuzzy(_)));
        let engine = crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap();
        let m = StrategySpec::build(s.check().unwrap(), &engine, 84.0, Path::new(".")).unwrap();
        assert_eq!(m.name(), "baseline");
        let default = StrategySpec::default();
        let m =
            StrategySpec::build(default.check().unwrap(), &engine, 84.0, Path::new(".")).unwrap();
        assert_eq!(m.name(), "fuzzy");
        // Round trip through YAML.
        let f: StrategySpec =
            serde_yaml::from_str("fuzzy: {rule_base: fuzzy_fuel, soc_low: 0.55}").unwrap();
        let back: StrategySpec = serde_yaml::from_str(&serde_yaml::to_string(&f).unwrap()).unwrap();
        assert_eq!(f, back);
        assert_eq!(f.describe(), "fuzzy fuzzy_fuel");
    }
}

mod fuzzy {
    use crate::powertrain::engine::map::EngineMap;
    use crate::powertrain::strategy::fuzzy::*;
    use crate::powertrain::strategy::optimal_line::{OptimalLine, OptimalLineSpec};
    use crate::powertrain::strategy::{EnergyManager, SplitDecision, SplitRequest};
    use std::path::Path;

    fn engine() -> EngineMap {
        crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap()
    }

    fn strategy(spec: &FuzzySpec) -> FuzzyStrategy {
        FuzzyStrategy::new(spec.check().unwrap(), &engine(), 84.0, Path::new(".")).unwrap()
    }

    fn request(soc: f64, torque: f64) -> SplitRequest {
        SplitRequest {
            dt_s: 1.0,
            shaft_speed_rad_per_s: 200.0,
            shaft_torque_request_n_m: torque,
            soc,
            engine_torque_max_n_m: 100.0,
            motor_torque_max_n_m: 60.0,
            motor_torque_min_n_m: -60.0,
            vehicle_speed_m_per_s: 10.0,
            engine_was_on: false,
        }
    }

    /// A strategy driven step after step, the engine running as the strategy decides (no standstill).
    struct Driven {
        s: FuzzyStrategy,
        on: bool,
    }

    impl Driven {
        fn new(s: &FuzzyStrategy) -> Self {
            Self {
                s: s.clone(),
                on: false,
            }
        }

        fn decide(&mut self, r: &SplitRequest) -> SplitDecision {
            let d = self.s.decide(&SplitRequest {
                engine_was_on: self.on,
                ..*r
            });
            self.on = d.engine_on;
            d
        }
    }

    #[test]
    fn scaling_maps_zero_t_opt_and_t_max_to_1_6_11() {
        let (t_opt, t_max) = (60.0, 100.0);
        for (t, x) in [
            (-5.0, 1.0),
            (0.0, 1.0),
            (30.0, 3.5),
            (60.0, 6.0),
            (80.0, 8.5),
            (100.0, 11.0),
            (150.0, 11.0),
        ] {
            assert!((scale_torque(t, t_opt, t_max) - x).abs() < 1e-12, "{t}");
        }
        for (u, t) in [
            (0.0, 0.0),
            (1.0, 0.0),
            (3.5, 30.0),
            (6.0, 60.0),
            (8.5, 80.0),
            (11.0, 100.0),
            (12.0, 100.0),
        ] {
            assert!((unscale_torque(u, t_opt, t_max) - t).abs() < 1e-12, "{u}");
        }
        // Round trip inside the universe.
        for i in 0..=100 {
            let t = i as f64;
            let back = unscale_torque(scale_torque(t, t_opt, t_max), t_opt, t_max);
            assert!((back - t).abs() < 1e-9);
        }
        let s = strategy(&FuzzySpec::default());
        assert_eq!(s.soc_scaled(0.6), 1.0);
        assert!((s.soc_scaled(0.65) - 6.0).abs() < 1e-12);
        assert_eq!(s.soc_scaled(0.7), 11.0);
        assert_eq!(s.soc_scaled(0.2), 1.0);
        assert_eq!(s.soc_scaled(0.9), 11.0);
    }

    #[test]
    fn the_line_is_eq6_and_the_rule_base_pulls_the_soc_to_the_band() {
        let spec = FuzzySpec::default();
        let s = strategy(&spec);
        let e = engine();
        let want = OptimalLine::compute(&e, &spec.optimal_line).unwrap();
        assert_eq!(s.optimal_line(), &want);
        assert_eq!(s.rule_base().info().name, "fuzzy_efficiency");
        assert_eq!(s.charge_torque_n_m(), 15.25);
        // At a request of T_opt and mid-band the efficiency table (row T6, column S6 → U6) answers T_opt.
        let w = 200.0;
        let t_max = e.torque_max_n_m(w);
        let t_opt = s.optimal_line().torque_n_m(w);
        let mid = s.command_n_m(t_opt, 0.65, w, t_max);
        assert!((mid - t_opt).abs() < 1e-9, "{mid} vs {t_opt}");
        // Lower SOC → more engine torque (charging), higher → less (assist), at every request.
        for k in 0..=10 {
            let t = t_max * k as f64 / 10.0;
            let lo = s.command_n_m(t, 0.6, w, t_max);
            let hi = s.command_n_m(t, 0.7, w, t_max);
            assert!(lo > hi, "{t}: {lo} vs {hi}");
        }
        // A NOx-weighted line gives another T_opt.
        let nox = FuzzySpec {
            optimal_line: OptimalLineSpec {
                weights: crate::powertrain::strategy::optimal_line::CostWeights {
                    fuel: 0.0,
                    hc: 0.0,
                    co: 0.0,
                    nox: 1.0,
                },
                ..Default::default()
            },
            ..Default::default()
        };
        assert_ne!(strategy(&nox).optimal_line(), s.optimal_line());
    }

    #[test]
    fn on_off_logic_with_hysteresis_braking_and_charging() {
        let s0 = strategy(&FuzzySpec::default());
        let t_opt = s0.optimal_line().torque_n_m(200.0).min(100.0);
        let mut s = Driven::new(&s0);
        // Braking: off, the motor regenerates.
        assert!(!s.decide(&request(0.65, -20.0)).engine_on);
        // Mid-band, stopped engine: stays off up to 0.3 T_opt, starts above.
        assert!(!s.decide(&request(0.65, 0.29 * t_opt)).engine_on);
        let d = s.decide(&request(0.65, 0.31 * t_opt));
        assert!(d.engine_on && d.engine_torque_n_m > 0.31 * t_opt, "{d:?}");
        // Running: stays on between the thresholds, stops at 0.2 T_opt.
        assert!(s.decide(&request(0.65, 0.25 * t_opt)).engine_on);
        assert!(!s.decide(&request(0.65, 0.19 * t_opt)).engine_on);
        assert!(!s.decide(&request(0.65, 0.25 * t_opt)).engine_on);
        // SOC feedback: at the top of the band the motor drives alone up to twice the threshold.
        assert!(!s.decide(&request(0.7, 0.55 * t_opt)).engine_on);
        // Above the band the feedback rises on: a running engine at 0.5 T_opt (it stays on at the top of
        // the band, 0.5 > 2 x 0.2) stops at half a band above it (3 x 0.2 = 0.6 T_opt, motor covering).
        let mut s_hi = Driven::new(&s0);
        assert!(s_hi.decide(&request(0.65, 0.5 * t_opt)).engine_on);
        assert!(s_hi.decide(&request(0.7, 0.5 * t_opt)).engine_on);
        assert!(!s_hi.decide(&request(0.75, 0.5 * t_opt)).engine_on);
        // More than the motor can give: the engine starts whatever the SOC.
        assert!(s.decide(&request(0.75, 61.0)).engine_on);
        // Below the band: charging latched, engine on even at a tiny request, at least request + 15.25.
        let mut s = Driven::new(&s0);
        let d = s.decide(&request(0.59, 1.0));
        assert!(s.s.charging() && d.engine_on);
        assert!(d.engine_torque_n_m >= 1.0 + 15.25 - 1e-9);
        let d = s.decide(&request(0.64, 90.0));
        assert!(
            s.s.charging() && d.engine_torque_n_m >= 90.0,
            "no assist while charging: {d:?}"
        );
        assert!(d.engine_torque_n_m <= 100.0);
        s.decide(&request(0.651, 1.0));
        assert!(!s.s.charging());
        // Deterministic: the same request and state give the same decision.
        let (mut a, mut b) = (Driven::new(&s0), Driven::new(&s0));
        for k in 0..50 {
            let r = request(0.6 + 0.002 * k as f64, (k * 7 % 90) as f64);
            assert_eq!(a.decide(&r), b.decide(&r));
        }
    }

    #[test]
    fn spec_defaults_and_range_checks_name_the_field() {
        let f: FuzzySpec = serde_yaml::from_str("{}").unwrap();
        assert_eq!(f, FuzzySpec::default());
        assert!(serde_yaml::from_str::<FuzzySpec>("{rule_bse: x}").is_err());
        for (yaml, field) in [
            ("{soc_low: 0.7, soc_high: 0.6}", "soc_high"),
            ("{soc_low: -0.1}", "soc_low"),
            (
                "{engine_on_torque_fraction: 0.1, engine_off_torque_fraction: 0.2}",
                "engine_off_torque_fraction",
            ),
            (
                "{engine_on_torque_fraction: 1.5}",
                "engine_on_torque_fraction",
            ),
            ("{charge_torque_n_m: -1}", "charge_torque_n_m"),
            ("{rule_base: ''}", "rule_base"),
            (
                "{optimal_line: {weights: {fuel: 0}}}",
                "optimal_line.weights",
            ),
            (
                "{optimal_line: {targets: {nox_g_per_kwh: -2}}}",
                "optimal_line.targets.nox_g_per_kwh",
            ),
        ] {
            let f: FuzzySpec = serde_yaml::from_str(yaml).unwrap();
            assert_eq!(f.validate().unwrap_err().field, field, "{yaml}");
        }
        let nonsense = FuzzySpec {
            rule_base: "fuzzy_nonsense".into(),
            ..Default::default()
        };
        let e = FuzzyStrategy::new(nonsense.check().unwrap(), &engine(), 84.0, Path::new("."))
            .unwrap_err();
        assert!(e.to_string().contains("fuzzy_efficiency"), "{e}");
        for name in ["fuzzy_fuel", "fuzzy_emissions", "FUZZY_EFFICIENCY"] {
            let spec = FuzzySpec {
                rule_base: name.into(),
                ..Default::default()
            };
            assert_eq!(strategy(&spec).name(), "fuzzy");
        }
    }
}

mod optimal_line {
    use crate::powertrain::engine::map::EngineMap;
    use crate::powertrain::engine::species::Species;
    use crate::powertrain::strategy::optimal_line::*;

    fn engine() -> EngineMap {
        crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            std::path::Path::new("."),
        )
        .unwrap()
    }

    #[test]
    fn fuel_only_weights_give_the_best_efficiency_torque() {
        // Independent truth: brake efficiency T ω / (fuel g/s · LHV) from the g/s map (not the g/kWh map the
        // line minimises), maximised by brute force on a ten times finer grid than the line uses.
        let e = engine();
        let line = OptimalLine::compute(&e, &OptimalLineSpec::default()).unwrap();
        let (speeds, torques) = line.points();
        let t_lo = e.torque_axis_n_m()[0];
        for (&w, &t_opt) in speeds.iter().zip(torques) {
            let t_hi = e.torque_max_n_m(w);
            let (mut best_t, mut best_eff) = (t_hi, 0.0);
            for i in 0..4001 {
                let t = t_lo + (t_hi - t_lo) * i as f64 / 4000.0;
                let eff = e.brake_efficiency(w, t);
                if eff > best_eff {
                    best_eff = eff;
                    best_t = t;
                }
            }
            let eff_at_opt = e.brake_efficiency(w, t_opt);
            // The efficiency reached on the line is within 0.5 % of the best there is at that speed.
            assert!(
                eff_at_opt > 0.995 * best_eff,
                "ω {w}: T_opt {t_opt} gives {eff_at_opt}, best {best_eff} at {best_t}"
            );
            assert!(t_opt <= t_hi + 1e-9 && t_opt >= t_lo - 1e-9);
        }
    }

    #[test]
    fn weight_on_nox_moves_the_line_as_the_nox_map_says() {
        let e = engine();
        let fuel = OptimalLine::compute(&e, &OptimalLineSpec::default()).unwrap();
        let spec = OptimalLineSpec {
            weights: CostWeights {
                fuel: 0.0,
                hc: 0.0,
                co: 0.0,
                nox: 1.0,
            },
            ..Default::default()
        };
        let nox = OptimalLine::compute(&e, &spec).unwrap();
        let (speeds, t_fuel) = fuel.points();
        let (_, t_nox) = nox.points();
        let mut moved = 0;
        for i in 0..speeds.len() {
            let w = speeds[i];
            // On the NOx line, brake-specific NOx is no higher than on the fuel line (it minimises it) ...
            let bs_nox = |t: f64| e.emission_g_per_kwh(Species::Nox, w, t);
            assert!(bs_nox(t_nox[i]) <= bs_nox(t_fuel[i]) + 1e-9, "ω {w}");
            // ... and bsfc no lower.
            assert!(
                e.fuel_g_per_kwh(w, t_fuel[i]) <= e.fuel_g_per_kwh(w, t_nox[i]) + 1e-9,
                "ω {w}"
            );
            if (t_nox[i] - t_fuel[i]).abs() > 1.0 {
                moved += 1;
            }
        }
        assert!(
            moved >= speeds.len() / 2,
            "the NOx weight should move most of the line, moved {moved}"
        );
    }

    #[test]
    fn bad_weights_and_targets_are_refused() {
        let mut s = OptimalLineSpec {
            weights: CostWeights {
                fuel: 0.0,
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(s.validate().unwrap_err().field, "weights");
        s.weights.fuel = -1.0;
        assert_eq!(s.validate().unwrap_err().field, "weights.fuel");
        let s = OptimalLineSpec {
            targets: CostTargets {
                nox_g_per_kwh: Some(0.0),
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(s.validate().unwrap_err().field, "targets.nox_g_per_kwh");
    }
}
