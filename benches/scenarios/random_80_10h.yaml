# Long-run check (docs/PERFORMANCE.md, target 3): scenarios/random_80.yaml's HEV-active variant driven for
# 10 hours (800 km of ISO 8608 class C road) at 1 ms, channels streamed to CSV at 100 Hz. Peak resident
# memory must stay bounded and the time per simulated second match the 195 s run's.
#   target/release/ashev run benches/scenarios/random_80_10h.yaml --formats csv --threads 1 --out /tmp/long
version: 1
name: random_80_10h
description: "ISO 8608 class C at 80 km/h for 10 h, HEV, skyhook, hot start"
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
    duration_s: 36000.0
suspension: {mode: skyhook}
powertrain:
  parallel_hev:
    thermal: {start: hot}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 1
