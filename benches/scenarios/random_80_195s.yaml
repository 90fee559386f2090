# The 195 s twin of random_80_10h.yaml (the same car and road), for the time per simulated second.
version: 1
name: random_80_195s
description: "ISO 8608 class C at 80 km/h for 195 s, HEV, skyhook, hot start"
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
suspension: {mode: skyhook}
powertrain:
  parallel_hev:
    thermal: {start: hot}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 1
