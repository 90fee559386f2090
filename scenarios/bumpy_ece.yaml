# yaml-language-server: $schema=./scenario.schema.json
# Disturbance I of the study (Table 2): the bumpy road traced at the speed of ECE-15 from a cold start,
# ride and powertrain simulated together. The bumpy road is not specified in the paper; ashev's default
# (docs/MODEL.md §5.2) is a road hump: 1-cos, 5 cm high, 5 m long, one every 25 m on both tracks.
# The four variants are the study's {conventional, HEV} x {passive, active}: the active suspension's supply
# power is drawn from the engine (conventional: extra engine torque) or from the electrical bus (HEV).
# The HEV variants run the zero-ΔSOC iteration (docs/MODEL.md §11): their fuel is the balanced fuel. Its tolerance
# is 1e-6 SOC (about 15 J of battery energy), not ADVISOR's 0.001 (about 15 kJ): on this 1 km cycle the AS
# costs about 1.8 kJ, and a coarser residual would outweigh it (docs/REPRODUCTION.md, finding 3).
version: 1
name: bumpy_ece
description: "Disturbance I: bumpy road at ECE-15, cold start, {conventional, HEV} x {passive, active}"
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
road:
  bumps:
    height_m: 0.05
    length_m: 5.0
    spacing_m: 25.0
    first_at_m: 25.0
    tracks: both
cycle:
  builtin: ece15
powertrain:
  conventional:
    thermal: {start: cold, ambient_c: 20}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 1
# Table 3's Δ % and the report's drawing order: each car's active variant against its own passive
# twin, the HEV's passive variant against the conventional car's (the baseline).
compare:
  baseline: conventional_passive
  pairs: {conventional_active: conventional_passive, hev_active: hev_passive}
variants:
  - name: conventional_passive
    suspension: {mode: passive}
  - name: conventional_active
    suspension: {mode: skyhook, c_sky_n_s_per_m: 2500.0, active_spring_scale: 0.75}
  - name: hev_passive
    suspension: {mode: passive}
    powertrain:
      parallel_hev:
        thermal: {start: cold, ambient_c: 20}
    simulation:
      soc_balance: {tolerance: 1.0e-6, max_runs: 12}
  - name: hev_active
    suspension: {mode: skyhook, c_sky_n_s_per_m: 2500.0, active_spring_scale: 0.75}
    powertrain:
      parallel_hev:
        thermal: {start: cold, ambient_c: 20}
    simulation:
      soc_balance: {tolerance: 1.0e-6, max_runs: 12}
