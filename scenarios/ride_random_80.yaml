# yaml-language-server: $schema=./scenario.schema.json
# Ride only: disturbance II of the study's Table 2 without the powertrain: an ISO 8608 class C random
# road (left and right tracks independent, seeded) at a constant 80 km/h for 195 s (the length of ECE-15).
version: 1
name: ride_random_80
description: ISO 8608 class C random road at 80 km/h, passive vs skyhook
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
simulation:
  dt_s: 0.001
  output_decimation: 10
variants:
  - name: passive
    suspension:
      mode: passive
  - name: active
    suspension:
      mode: skyhook
