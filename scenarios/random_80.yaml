# yaml-language-server: $schema=./scenario.schema.json
# Disturbance II of the study (Table 2): an ISO 8608 class C random road (left and right tracks independent,
# seeded) at a constant 80 km/h for 195 s (the length of ECE-15) from a hot start, ride and powertrain
# simulated together, {conventional, HEV} x {passive, active}.
# The HEV variants run the zero-ΔSOC iteration (docs/MODEL.md §11) to 1e-6 SOC, as bumpy_ece: their fuel is the
# balanced fuel (at this steady 80 km/h the balance sits above the fuzzy controller's SOC band).
version: 1
name: random_80
description: "Disturbance II: ISO 8608 class C at 80 km/h, hot start, {conventional, HEV} x {passive, active}"
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
road:
  iso8608:
    class: C
    seed: 1
    tracks: independent
cycle:
  constant:
    speed_kmh: 80.0
    duration_s: 195.0
powertrain:
  conventional:
    thermal: {start: hot}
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
    suspension: {mode: skyhook}
  - name: hev_passive
    suspension: {mode: passive}
    powertrain:
      parallel_hev:
        thermal: {start: hot}
    simulation:
      soc_balance: {tolerance: 1.0e-6, max_runs: 12}
  - name: hev_active
    suspension: {mode: skyhook}
    powertrain:
      parallel_hev:
        thermal: {start: hot}
    simulation:
      soc_balance: {tolerance: 1.0e-6, max_runs: 12}
