mod lag {
    use crate::numerics::lag::*;

    #[test]
    fn a_step_in_demand_gives_the_exact_first_order_response() {
        // Truth: y(t) = u (1 − e^{−t/τ}) from 0; ∫(u − y) = u τ (1 − e^{−t/τ}).
        let (tau, u) = (0.2, 50.0);
        for dt in [1e-3f64, 0.01, 0.1, 1.0] {
            let mut lag = FirstOrderLag::new(tau, 0.0);
            let n = (1.0 / dt).round() as usize;
            let (mut deficit, mut work) = (0.0, 0.0);
            for k in 1..=n {
                let s = lag.advance(dt, u, -100.0, 100.0);
                let t = k as f64 * dt;
                assert!(
                    (s.end - u * (1.0 - (-t / tau).exp())).abs() < 1e-9,
                    "dt {dt}"
                );
                deficit += s.deficit_integral;
                work += s.average * dt;
                assert_eq!(s.surplus_integral, 0.0);
            }
            let want = u * tau * (1.0 - (-1.0f64 / tau).exp());
            assert!(
                (deficit - want).abs() < 1e-9,
                "dt {dt}: {deficit} vs {want}"
            );
            // ∫y dt = u t − deficit.
            assert!((work - (u - want)).abs() < 1e-9, "dt {dt}");
        }
    }

    #[test]
    fn falling_demand_is_a_surplus_and_zero_tau_is_instantaneous() {
        let mut lag = FirstOrderLag::new(0.5, 10.0);
        let s = lag.advance(0.5, 0.0, -5.0, 20.0);
        let want = 10.0 * 0.5 * (1.0 - (-1.0f64).exp());
        assert!((s.surplus_integral - want).abs() < 1e-12);
        assert_eq!(s.deficit_integral, 0.0);
        assert!((s.average - want / 0.5).abs() < 1e-12);
        let mut fast = FirstOrderLag::new(0.0, 3.0);
        let s = fast.advance(0.1, 7.0, 0.0, 10.0);
        assert_eq!((s.end, s.average, s.deficit_integral), (7.0, 7.0, 0.0));
        // The start is clamped into the limits of the step.
        let mut l = FirstOrderLag::new(0.2, 90.0);
        let s = l.advance(1e-9, 60.0, 0.0, 60.0);
        assert!((s.average - 60.0).abs() < 1e-6);
        assert!(FirstOrderLag::new(f64::NAN, 0.0).tau_s() == 0.0);
    }
}

mod rk4 {
    use crate::numerics::rk4::*;
    use nalgebra::Vector2;

    #[test]
    fn exponential_decay_is_accurate() {
        let mut f = |_t: f64, x: &Vector2<f64>| Vector2::new(-x[0], -2.0 * x[1]);
        let mut x = Vector2::new(1.0, 1.0);
        let h = 0.01;
        for i in 0..100 {
            x = step(&mut f, i as f64 * h, &x, h);
        }
        assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
        assert!((x[1] - (-2.0f64).exp()).abs() < 1e-8);
    }
}

mod table {
    use crate::numerics::table::*;

    #[test]
    fn table1_interpolates_clamps_and_extrapolates() {
        let t = Table1::new(
            vec![0.0, 1.0, 3.0],
            vec![0.0, 10.0, 30.0],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert_eq!(t.eval(0.5), 5.0);
        assert_eq!(t.eval(2.0), 20.0);
        assert_eq!(t.eval(3.0), 30.0);
        assert_eq!(t.eval(-1.0), 0.0);
        assert_eq!(t.eval(5.0), 30.0);
        let l = Table1::new(
            vec![0.0, 1.0, 3.0],
            vec![0.0, 10.0, 30.0],
            Extrapolation::Linear,
        )
        .unwrap();
        assert_eq!(l.eval(-1.0), -10.0);
        assert_eq!(l.eval(5.0), 50.0);
    }

    #[test]
    fn table1_rejects_bad_axes_and_values() {
        let e = Table1::new(vec![0.0, 0.0], vec![1.0, 2.0], Extrapolation::Clamp).unwrap_err();
        assert_eq!(e.field, "x[1]");
        assert!(e.message.contains("strictly increasing"));
        assert!(Table1::new(vec![0.0], vec![1.0], Extrapolation::Clamp).is_err());
        let e = Table1::new(vec![0.0, 1.0], vec![1.0], Extrapolation::Clamp).unwrap_err();
        assert_eq!(e.field, "y");
        let e = Table1::new(vec![0.0, 1.0], vec![1.0, f64::NAN], Extrapolation::Clamp).unwrap_err();
        assert_eq!(e.field, "y[1]");
    }

    #[test]
    fn table2_is_bilinear_between_grid_points() {
        // z = 1 + 2x + 3y + 4xy is reproduced exactly by bilinear interpolation.
        let x = vec![0.0, 1.0, 2.5];
        let y = vec![-1.0, 0.5, 2.0, 4.0];
        let f = |x: f64, y: f64| 1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y;
        let z = x
            .iter()
            .map(|&xi| y.iter().map(|&yj| f(xi, yj)).collect())
            .collect();
        let t = Table2::new(x, y, z, Extrapolation::Clamp).unwrap();
        for &(px, py) in &[(0.3, -0.2), (1.7, 3.1), (2.5, 4.0), (0.0, -1.0), (1.0, 0.5)] {
            assert!(
                (t.eval(px, py) - f(px, py)).abs() < 1e-12,
                "at ({px}, {py})"
            );
        }
        // Clamped outside.
        assert!((t.eval(-5.0, 10.0) - f(0.0, 4.0)).abs() < 1e-12);
    }

    #[test]
    fn counting_search_matches_the_binary_search() {
        // Short axes are searched by counting: the same interval as the binary search everywhere, also
        // on the points themselves, outside the axis and for NaN.
        for n in [2usize, 3, 7, 12, 32, 33, 40] {
            let axis: Vec<f64> = (0..n).map(|i| (i * i) as f64 * 0.5 - 3.0).collect();
            let mut probes: Vec<f64> = axis.clone();
            probes.extend(axis.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            probes.extend([-1e9, 1e9, f64::NAN, f64::NEG_INFINITY, f64::INFINITY]);
            for x in probes {
                let p = axis.partition_point(|&a| a <= x);
                assert_eq!(
                    interval(&axis, x),
                    p.saturating_sub(1).min(n - 2),
                    "n {n} x {x}"
                );
            }
        }
        let t = Table1::new(
            vec![0.0, 1.0, 3.0],
            vec![0.0, 10.0, 30.0],
            Extrapolation::Clamp,
        )
        .unwrap();
        let u = Table1::new(
            vec![0.0, 1.0, 3.0],
            vec![5.0, 1.0, 2.0],
            Extrapolation::Clamp,
        )
        .unwrap();
        assert!(t.same_axis(&u));
        for x in [-1.0, 0.5, 2.0, 7.0] {
            assert_eq!(u.eval_at(t.locate(x)), u.eval(x));
        }
    }

    #[test]
    fn partial_and_hinted_locates_give_the_full_lookup() {
        let x: Vec<f64> = vec![0.0, 1.0, 2.5];
        let y: Vec<f64> = vec![-1.0, 0.5, 2.0, 4.0];
        let z = x
            .iter()
            .map(|&xi| y.iter().map(|&yj| (xi * 3.0 + yj).sin()).collect())
            .collect();
        let t = Table2::new(x, y, z, Extrapolation::Linear).unwrap();
        for px in [-0.5, 0.3, 1.0, 2.5, 9.0] {
            let cx = t.locate_x(px);
            for py in [-3.0, -1.0, 0.2, 0.5, 1.9, 4.0, 7.0, f64::NAN] {
                let want = t.eval(px, py);
                assert_eq!(t.eval_at(t.locate_y(cx, py)).to_bits(), want.to_bits());
                for hint in 0..5 {
                    let (c, _) = t.locate_y_near(cx, py, hint);
                    assert_eq!(t.eval_at(c).to_bits(), want.to_bits(), "{px} {py} {hint}");
                }
            }
        }
    }

    #[test]
    fn table2_rejects_wrong_shape_and_nan() {
        let e = Table2::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![0.0, 1.0]],
            Extrapolation::Clamp,
        )
        .unwrap_err();
        assert_eq!(e.field, "z");
        let e = Table2::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![0.0, 1.0], vec![0.0]],
            Extrapolation::Clamp,
        )
        .unwrap_err();
        assert_eq!(e.field, "z[1]");
        let e = Table2::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![0.0, 1.0], vec![0.0, f64::INFINITY]],
            Extrapolation::Clamp,
        )
        .unwrap_err();
        assert_eq!(e.field, "z[1][1]");
    }

    #[test]
    fn deserialisation_runs_the_same_checks_and_round_trips() {
        let bad: Result<Table1, _> = serde_yaml::from_str("x: [0, 2, 1]\ny: [0, 1, 2]\n");
        assert!(bad.unwrap_err().to_string().contains("strictly increasing"));
        let bad: Result<Table2, _> =
            serde_yaml::from_str("x: [0, 1]\ny: [0, 1]\nz: [[0, 1], [2]]\n");
        assert!(bad.is_err());
        let t: Table2 = serde_yaml::from_str(
            "x: [0, 1]\ny: [0, 1]\nz: [[0, 1], [2, 3]]\nextrapolation: linear\n",
        )
        .unwrap();
        let back: Table2 = serde_yaml::from_str(&serde_yaml::to_string(&t).unwrap()).unwrap();
        assert_eq!(t, back);
        let t1 = Table1::new(vec![0.0, 1.0], vec![2.0, 3.0], Extrapolation::Linear).unwrap();
        let back: Table1 = serde_yaml::from_str(&serde_yaml::to_string(&t1).unwrap()).unwrap();
        assert_eq!(t1, back);
    }
}
