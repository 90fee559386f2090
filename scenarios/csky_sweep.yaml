# yaml-language-server: $schema=./scenario.schema.json
# Design study (issue 13): the skyhook gain C_sky x the active car's spring scale on Disturbance I (the
# bumpy road at ECE-15, cold start), both cars with the active suspension. 6 x 3 = 18 points, 36 runs;
# the powertrain steps every 10 ride steps (10 ms), the study's comparison at a tenth of the cost.
# `ashev run scenarios/csky_sweep.yaml --formats none` writes OUT/csky_sweep/sweep.csv.
version: 1
name: csky_sweep
description: "C_sky x spring scale on the bumpy road at ECE-15, both cars, active suspension"
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
suspension: {mode: skyhook}
road:
  bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 25.0, tracks: both}
cycle:
  builtin: ece15
powertrain:
  conventional:
    thermal: {start: cold, ambient_c: 20}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 10
variants:
  - name: conventional_active
  - name: hev_active
    powertrain:
      parallel_hev:
        thermal: {start: cold, ambient_c: 20}
sweep:
  axes:
    suspension.c_sky_n_s_per_m: [500, 1000, 1500, 2500, 4000, 6000]
    suspension.active_spring_scale: [0.5, 0.75, 1.0]
