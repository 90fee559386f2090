# yaml-language-server: $schema=./scenario.schema.json
# Ride only: the study's bumpy road (docs/MODEL.md §5.2: 1-cos humps 5 cm high, 5 m long, one every 25 m on both
# tracks) driven at a constant 40 km/h, passive against fully active skyhook suspension.
version: 1
name: ride_bump
description: Repeated 1-cos road humps at 40 km/h, passive vs skyhook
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
  constant:
    speed_kmh: 40.0
    duration_s: 30.0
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
      c_sky_n_s_per_m: 2500.0
      active_spring_scale: 0.75
