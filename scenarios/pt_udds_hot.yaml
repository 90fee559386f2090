# yaml-language-server: $schema=./scenario.schema.json
# Powertrain only (no ride): the study's conventional car and its parallel hybrid on UDDS from a hot start
# (engine at its thermostat, catalyst warm). Figures and their discussion: docs/VALIDATION.md.
version: 1
name: pt_udds_hot
description: Conventional vs parallel HEV on UDDS, hot start, powertrain only
vehicle:
  base: small_car
  # The study's unified vehicle: Table 1's masses for both cars, whatever their parts (docs/MODEL.md §2.3).
  mass: {mode: fixed}
cycle:
  builtin: udds
powertrain:
  conventional:
    thermal: {start: hot}
simulation:
  dt_s: 1.0
  output_decimation: 1
variants:
  - name: conventional
  - name: hev
    powertrain:
      parallel_hev:
        thermal: {start: hot}
