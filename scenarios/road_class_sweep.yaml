# yaml-language-server: $schema=./scenario.schema.json
# Design study (issue 13): where does the paper's finding 2 (the active suspension's power is small on
# a random road at constant speed) hold? ISO 8608 classes A-E x 40, 60 and 80 km/h for 195 s (the length
# of ECE-15), hot start, {conventional, HEV} x {passive, active}: 15 points, 60 runs, the powertrain
# stepping every 10 ride steps. `ashev run scenarios/road_class_sweep.yaml --formats none` writes
# OUT/road_class_sweep/sweep.csv; docs/REPRODUCTION.md reads it.
version: 1
name: road_class_sweep
description: "ISO 8608 classes A-E x 40/60/80 km/h, {conventional, HEV} x {passive, active}"
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
road:
  iso8608: {class: C, seed: 1, tracks: independent}
cycle:
  constant: {speed_kmh: 80.0, duration_s: 195.0}
powertrain:
  conventional:
    thermal: {start: hot}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 10
variants:
  - name: conventional_passive
    suspension: {mode: passive}
  - name: conventional_active
    suspension: {mode: skyhook}
  - name: hev_passive
    suspension: {mode: passive}
    powertrain:
      parallel_hev:
        thermal: {start: hot}
  - name: hev_active
    suspension: {mode: skyhook}
    powertrain:
      parallel_hev:
        thermal: {start: hot}
sweep:
  axes:
    road.iso8608.class: [A, B, C, D, E]
    cycle.constant.speed_kmh: [40, 60, 80]
  # Table 3's figures and the AS power that finding 2 is about.
  metrics:
    - powertrain.fuel_l_per_100km
    - powertrain.fuel_l_per_100km_soc_corrected
    - powertrain.hc_g_per_km
    - powertrain.co_g_per_km
    - powertrain.nox_g_per_km
    - active_suspension.energy_j
    - active_suspension.mean_power_w
    - active_suspension.mean_positive_power_w
    - active_suspension.peak_power_w
    - ride.bounce_acc_rms_m_per_s2
    - ride.iso2631_wk_rms_m_per_s2
    - powertrain.soc_start
    - powertrain.soc_end
