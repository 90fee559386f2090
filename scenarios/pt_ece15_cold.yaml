# yaml-language-server: $schema=./scenario.schema.json
# Powertrain only (no ride): the study's conventional car and its parallel hybrid on ECE-15 from a cold
# start (engine and catalyst at 20 degC). Figures and their discussion: docs/VALIDATION.md.
version: 1
name: pt_ece15_cold
description: Conventional vs parallel HEV on ECE-15, cold start, powertrain only
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
cycle:
  builtin: ece15
powertrain:
  conventional:
    thermal: {start: cold, ambient_c: 20}
simulation:
  dt_s: 0.1
  output_decimation: 10
variants:
  - name: conventional
  - name: hev
    powertrain:
      parallel_hev:
        thermal: {start: cold, ambient_c: 20}
