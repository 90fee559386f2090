# yaml-language-server: $schema=./scenario.schema.json
# A study beyond the paper (issue 12, docs/MODEL.md §4): which active-suspension law buys the most comfort per
# joule on the study's Disturbance I (the bumpy road at ECE-15, cold start, as scenarios/bumpy_ece.yaml),
# what a physical actuator and regeneration change, on the HEV (variants named by the law) and on the
# conventional car (the same variants, prefixed `conventional_`). docs/BEYOND.md tabulates the results
# (made by docs/beyond.sh).
#
# Laws (all fully active laws keep the passive damper and the study's 3/4 springs; the semi-active damper
# replaces the passive damper and keeps the full springs):
# - skyhook: the study's C_sky = 2500 N s/m (docs/MODEL.md §4.1); groundhook C_gnd = 2500 N s/m; hybrid alpha 0.8 of the two (at 0.5 with equal gains
#   it would be a passive damper of 1250 N s/m: F = -1250 (ż_b - ż_w));
# - semi_active: a continuously variable damper following skyhook 2500 N s/m within [300, 5000] N s/m
#   (the passive dampers are 2400/2500 N s/m);
# - lqr: the default weights of `suspension.control.lqr.weights` with a heavier bounce weight.
# Actuator of skyhook_limited and skyhook_regen: a tubular permanent-magnet actuator of the kind of
# Gysen, Paulides, Janssen, Lomonova, "Active electromagnetic suspension system for improved vehicle
# dynamics", IEEE Trans. Veh. Technol. 59(3), 2010, 1156-1163 (DOI 10.1109/TVT.2009.2038706). The figures
# below are ASSUMED values of that order, not read from the paper (its text could not be checked in this
# round): force limit 1000 N per corner, 20 Hz bandwidth, force constant 100 N/A, coil resistance 1 ohm
# (copper loss 100 W per corner at the force limit).
version: 1
name: as_laws
description: "Beyond the paper: AS control laws, a physical actuator and regeneration on Bumpy-ECE, HEV and conventional"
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
  parallel_hev:
    thermal: {start: cold, ambient_c: 20}
simulation:
  dt_s: 0.001
  output_decimation: 10
  powertrain_every_n_steps: 1
variants:
  - name: passive
  - name: skyhook
    suspension: {control: {skyhook: {c_sky_n_s_per_m: 2500.0}}}
  - name: groundhook
    suspension: {control: {groundhook: {c_gnd_n_s_per_m: 2500.0}}}
  - name: hybrid
    suspension: {control: {hybrid: {c_sky_n_s_per_m: 2500.0, c_gnd_n_s_per_m: 2500.0, alpha: 0.8}}}
  - name: semi_active
    suspension:
      control:
        semi_active: {law: skyhook, c_sky_n_s_per_m: 2500.0, c_min_n_s_per_m: 300.0, c_max_n_s_per_m: 5000.0}
  - name: lqr
    suspension:
      control:
        lqr: {weights: {bounce_acc: 10.0}}
  - name: skyhook_limited
    suspension:
      control: {skyhook: {c_sky_n_s_per_m: 2500.0}}
      actuator:
        force_max_n: 1000.0
        bandwidth_hz: 20.0
        electromagnetic: {force_constant_n_per_a: 100.0, resistance_ohm: 1.0}
  - name: skyhook_regen
    suspension:
      control: {skyhook: {c_sky_n_s_per_m: 2500.0}}
      actuator:
        force_max_n: 1000.0
        bandwidth_hz: 20.0
        electromagnetic: {force_constant_n_per_a: 100.0, resistance_ohm: 1.0}
      regeneration: {efficiency: 0.7}
  # The same on the conventional car.
  - name: conventional_passive
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
  - name: conventional_skyhook
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension: {control: {skyhook: {c_sky_n_s_per_m: 2500.0}}}
  - name: conventional_groundhook
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension: {control: {groundhook: {c_gnd_n_s_per_m: 2500.0}}}
  - name: conventional_hybrid
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension: {control: {hybrid: {c_sky_n_s_per_m: 2500.0, c_gnd_n_s_per_m: 2500.0, alpha: 0.8}}}
  - name: conventional_semi_active
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension:
      control:
        semi_active: {law: skyhook, c_sky_n_s_per_m: 2500.0, c_min_n_s_per_m: 300.0, c_max_n_s_per_m: 5000.0}
  - name: conventional_lqr
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension:
      control:
        lqr: {weights: {bounce_acc: 10.0}}
  - name: conventional_skyhook_limited
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension:
      control: {skyhook: {c_sky_n_s_per_m: 2500.0}}
      actuator:
        force_max_n: 1000.0
        bandwidth_hz: 20.0
        electromagnetic: {force_constant_n_per_a: 100.0, resistance_ohm: 1.0}
  - name: conventional_skyhook_regen
    powertrain: {conventional: {thermal: {start: cold, ambient_c: 20}}}
    suspension:
      control: {skyhook: {c_sky_n_s_per_m: 2500.0}}
      actuator:
        force_max_n: 1000.0
        bandwidth_hz: 20.0
        electromagnetic: {force_constant_n_per_a: 100.0, resistance_ohm: 1.0}
      regeneration: {efficiency: 0.7}
