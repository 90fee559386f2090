use super::*;

#[test]
fn every_channel_has_a_unit_from_its_name() {
    assert_eq!(channel_unit("bounce_acc_m_per_s2"), "m/s^2");
    assert_eq!(channel_unit("pitch_acc_rad_per_s2"), "rad/s^2");
    assert_eq!(channel_unit("speed_m_per_s"), "m/s");
    assert_eq!(channel_unit("tyre_force_fl_n"), "N");
    assert_eq!(channel_unit("soc"), "1");
    let base = BASE_CHANNELS.iter().map(|(name, _)| *name);
    for c in base.chain(RIDE_CHANNELS.iter().map(|(name, _)| *name)) {
        assert_ne!(channel_unit(c), "1", "{c} has no unit suffix");
    }
}

mod iso2631 {
    use crate::record::iso2631::*;
    use std::f64::consts::PI;

    /// ISO 2631-1:1997 Table 3, column W_k (weighting factor × 1000) at the nominal one-third-octave
    /// band centres 0.1 Hz to 400 Hz. Transcribed from the standard's table as reproduced in several
    /// independent public sources (vibration-analysis scripts quoting "ISO 2631-1 Table 3"), which agree
    /// entry for entry; e.g. 1 Hz: 482, 4 Hz: 967, 8 Hz: 1036, 16 Hz: 768.
    const TABLE3_WK: [(f64, f64); 37] = [
        (0.1, 31.2),
        (0.125, 48.6),
        (0.16, 79.0),
        (0.2, 121.0),
        (0.25, 182.0),
        (0.315, 263.0),
        (0.4, 352.0),
        (0.5, 418.0),
        (0.63, 459.0),
        (0.8, 477.0),
        (1.0, 482.0),
        (1.25, 484.0),
        (1.6, 494.0),
        (2.0, 531.0),
        (2.5, 631.0),
        (3.15, 804.0),
        (4.0, 967.0),
        (5.0, 1039.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (10.0, 988.0),
        (12.5, 902.0),
        (16.0, 768.0),
        (20.0, 636.0),
        (25.0, 513.0),
        (31.5, 405.0),
        (40.0, 314.0),
        (50.0, 246.0),
        (63.0, 186.0),
        (80.0, 132.0),
        (100.0, 88.7),
        (125.0, 54.0),
        (160.0, 28.5),
        (200.0, 15.2),
        (250.0, 7.90),
        (315.0, 3.98),
        (400.0, 1.95),
    ];

    fn table3(f_hz: f64) -> f64 {
        TABLE3_WK
            .iter()
            .find(|(f, _)| *f == f_hz)
            .map(|(_, w)| w / 1000.0)
            .unwrap()
    }

    /// Steady-state gain measured by simulation: a sine of amplitude 1 m/s² at `f_hz`, 10 s to settle
    /// (the slowest pole, the 0.4 Hz high-pass, decays as e^{-1.78 t}), then RMS(out)/RMS(in) over 20
    /// periods.
    fn simulated_gain(dt_s: f64, f_hz: f64) -> f64 {
        let mut w = WkFilter::new(dt_s).unwrap();
        let settle = (10.0 / dt_s).round() as usize;
        let measure = (20.0 / f_hz / dt_s).round() as usize;
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..settle + measure {
            let x = (2.0 * PI * f_hz * i as f64 * dt_s).sin();
            let y = w.step(x);
            if i >= settle {
                sx += x * x;
                sy += y * y;
            }
        }
        (sy / sx).sqrt()
    }

    #[test]
    fn analog_gain_matches_iso2631_table3() {
        // Table 3 is the Annex A formula evaluated at the nominal band centres and printed to three
        // significant figures; half a unit in the last printed digit is at most 0.4 % (at 132, 80 Hz).
        // The formula matches every entry 0.1 Hz to 400 Hz within 0.3 %; allow 0.5 %.
        for (f, w1000) in TABLE3_WK {
            let g = wk_gain_analog(f);
            let rel = g / (w1000 / 1000.0) - 1.0;
            assert!(
                rel.abs() < 0.005,
                "{f} Hz: analog {g:.5}, table {w1000}, {rel:+.4}"
            );
        }
        assert_eq!(wk_gain_analog(0.0), 0.0);
        assert_eq!(wk_gain_analog(-4.0), wk_gain_analog(4.0));
    }

    #[test]
    fn simulated_sine_gain_at_1ms_matches_table3() {
        for f in [1.0, 4.0, 8.0, 16.0] {
            let g = simulated_gain(1e-3, f);
            let t = table3(f);
            let rel = g / t - 1.0;
            println!(
                "{f:5} Hz: simulated {g:.4}, table {t:.3}, {:+.2} %",
                100.0 * rel
            );
            assert!(rel.abs() < 0.03, "{f} Hz: simulated {g:.4}, table {t}");
        }
    }

    #[test]
    fn digital_response_follows_analog() {
        // dt = 1 ms: within 0.5 % from 0.1 Hz to 40 Hz, 1.5 % at 80 Hz.
        let w = WkFilter::new(1e-3).unwrap();
        for (f, _) in TABLE3_WK.iter().filter(|(f, _)| *f <= 80.0) {
            let rel = w.digital_gain(*f) / wk_gain_analog(*f) - 1.0;
            let tol = if *f <= 40.0 { 0.005 } else { 0.015 };
            assert!(rel.abs() < tol, "dt 1 ms, {f} Hz: {rel:+.4}");
        }
        // dt = 4 ms (coarsest accepted): within 0.5 % to 16 Hz, 8 % at 40 Hz.
        let w = WkFilter::new(MAX_DT_S).unwrap();
        for (f, _) in TABLE3_WK.iter().filter(|(f, _)| *f <= 40.0) {
            let rel = w.digital_gain(*f) / wk_gain_analog(*f) - 1.0;
            let tol = if *f <= 16.0 { 0.005 } else { 0.08 };
            assert!(rel.abs() < tol, "dt 4 ms, {f} Hz: {rel:+.4}");
        }
        // Very fine steps stay well conditioned.
        for dt in [1e-5, MIN_DT_S] {
            let w = WkFilter::new(dt).unwrap();
            for f in [0.1, 1.0, 8.0, 80.0] {
                let rel = w.digital_gain(f) / wk_gain_analog(f) - 1.0;
                assert!(rel.abs() < 1e-3, "dt {dt}, {f} Hz: {rel:+.2e}");
            }
        }
    }

    #[test]
    fn constant_input_decays_to_zero() {
        let mut w = WkFilter::new(1e-3).unwrap();
        let mut y = f64::NAN;
        for _ in 0..30_000 {
            y = w.step(9.81);
        }
        assert!(y.abs() < 1e-9 * 9.81, "after 30 s of 1 g: {y}");
    }

    #[test]
    fn reset_returns_to_rest() {
        let mut fresh = WkFilter::new(2e-3).unwrap();
        let mut used = fresh.clone();
        for i in 0..1000 {
            used.step((i as f64 * 0.1).sin() + 3.0);
        }
        used.reset();
        for i in 0..100 {
            let x = (i as f64 * 0.37).cos();
            assert_eq!(used.step(x), fresh.step(x));
        }
        assert_eq!(used.dt_s(), 2e-3);
    }

    #[test]
    fn new_rejects_bad_time_steps() {
        for dt in [
            0.0,
            -1e-3,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.005,
            0.01,
            1e-7,
        ] {
            let e = WkFilter::new(dt).unwrap_err();
            assert_eq!(e.field, "dt_s", "{dt}");
            assert!(e.message.contains("0.004"), "{}", e.message);
        }
        for dt in [MIN_DT_S, 1e-4, 1e-3, MAX_DT_S] {
            assert!(WkFilter::new(dt).is_ok(), "{dt}");
        }
    }
}

mod metrics {
    use crate::record::metrics::*;

    #[test]
    fn rms_and_peak_of_a_sampled_sine() {
        // RMS of a full-period sampled sine is amplitude/√2 exactly (discrete orthogonality).
        let mut s = Stat::default();
        let n = 1000;
        for k in 0..n {
            s.push(3.0 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin());
        }
        assert!((s.rms() - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((s.peak() - 3.0).abs() < 1e-12);
        assert_eq!(Stat::default().rms(), 0.0);
    }

    #[test]
    fn the_active_suspension_metrics_are_the_accounted_figures_read_back() {
        use crate::record::RideFrame;
        use crate::ride::{ActuatorEnergy, ActuatorStep};
        // The figures the ride side accounted, arbitrary but distinct: the recorder passes them on
        // (the peak is the largest supply power seen), whatever the asked forces say.
        let mut rec = RideRecorder::new(1e-3, [3000.0; 4]).unwrap();
        let mut frame = RideFrame::default();
        for (p, limited_s) in [(70.0, 0.25), (90.0, 0.5), (20.0, 0.5)] {
            frame.actuator = ActuatorStep {
                supply_power_w: p,
                regenerated_power_w: 1.0,
                limited: false,
                limited_s,
            };
            frame.corners[0].actuator_force_asked_n = 1e9;
            rec.record(&mut frame, 1e-3);
        }
        let energy = ActuatorEnergy {
            supply_energy_j: 12.0,
            regenerated_energy_j: 5.0,
            copper_loss_j: 3.0,
            net_work_j: -8.0,
            positive_electrical_energy_j: 9.0,
        };
        let (_, a) = rec.metrics(&frame, &energy, 4.0);
        assert_eq!(a.energy_j, 12.0);
        assert_eq!(a.regenerated_energy_j, 5.0);
        assert_eq!(a.net_energy_j, 7.0);
        assert_eq!(a.copper_loss_j, 3.0);
        assert_eq!(a.mean_power_w, -2.0);
        assert_eq!(a.mean_positive_power_w, 2.25);
        assert_eq!(a.peak_power_w, 90.0);
        assert_eq!(a.force_limited_s, 0.5);
    }
}

#[test]
fn ride_channels_keep_their_names_and_order() {
    // Public interface: the CSV header, the MCAP fields and the Python columns.
    let want = [
        "road_fl_m",
        "road_fr_m",
        "road_rl_m",
        "road_rr_m",
        "body_bounce_m",
        "body_pitch_rad",
        "body_roll_rad",
        "bounce_acc_m_per_s2",
        "pitch_acc_rad_per_s2",
        "roll_acc_rad_per_s2",
        "bounce_acc_wk_m_per_s2",
        "travel_fl_m",
        "travel_fr_m",
        "travel_rl_m",
        "travel_rr_m",
        "tyre_force_fl_n",
        "tyre_force_fr_n",
        "tyre_force_rl_n",
        "tyre_force_rr_n",
        "actuator_force_fl_n",
        "actuator_force_fr_n",
        "actuator_force_rl_n",
        "actuator_force_rr_n",
        "actuator_power_fl_w",
        "actuator_power_fr_w",
        "actuator_power_rl_w",
        "actuator_power_rr_w",
        "actuator_force_asked_fl_n",
        "actuator_force_asked_fr_n",
        "actuator_force_asked_rl_n",
        "actuator_force_asked_rr_n",
        "actuator_electrical_power_fl_w",
        "actuator_electrical_power_fr_w",
        "actuator_electrical_power_rl_w",
        "actuator_electrical_power_rr_w",
        "as_supply_power_w",
        "as_regenerated_power_w",
    ];
    let got: Vec<&str> = RIDE_CHANNELS.iter().map(|(name, _)| *name).collect();
    assert_eq!(got, want);
    let base: Vec<&str> = BASE_CHANNELS.iter().map(|(name, _)| *name).collect();
    assert_eq!(base, ["time_s", "speed_m_per_s", "distance_m"]);
}
