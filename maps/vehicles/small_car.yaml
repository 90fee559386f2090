# The study's vehicle: one "unified" small car for ride and powertrain (ashev docs/MODEL.md §2).
version: 1
name: small_car
description: Small car of Montazeri-Gh & Soleymani (2008) Table 1, road load from ADVISOR VEH_SMCAR / WH_SMCAR
source:
  ride: >-
    M. Montazeri-Gh, M. Soleymani, "Active Suspension System in Parallel Hybrid Electric Vehicles",
    IUST International Journal of Engineering Science 19(5-1), 2008, pp. 97-104, Table 1. Corrected: track width
    1.44 m (Table 1 prints 0.144 m, a decimal slip: at 0.144 m roll is statically unstable).
  road_load: >-
    NREL ADVISOR 2003-00-r0116, data/vehicle/VEH_SMCAR.m (veh_CD, veh_FA, veh_air_density, veh_gravity) and
    data/wheel/WH_SMCAR.m (wh_radius, wh_1st_rrc, wh_inertia), from sateesh12/impact-of-uc-on-li-ion,
    advisor/data, commit e2748479579838b92d7c4543dbd9669ee65e78d0.
  mass: >-
    NREL ADVISOR 2003-00-r0116, data/vehicle/VEH_SMCAR.m: veh_glider_mass = (2325/2.205)-462 kg (a 1994 Saturn
    SL1's 2325 lb curb mass less the 462 kg of its scaled 95 kW engine and 5-speed gearbox) and veh_cargo_mass =
    136 kg, from the same copy and commit. The ride section's masses stay the study's (Table 1); with mass.mode
    built_up they give the radii of gyration and the unsprung masses (docs/MODEL.md §2.5).
licence: >-
  ADVISOR data: ADVISOR license (advisor/license.txt), permissive MIT-style, Copyright (C) 2002-2011 Alliance for
  Sustainable Energy, LLC; this notice is kept as it requires. ADVISOR is a registered trademark of the Alliance
  for Sustainable Energy, LLC. Ride data: published figures of the cited paper.
ride:
  sprung_mass_kg: 1375.9
  roll_inertia_kg_m2: 484.4
  pitch_inertia_kg_m2: 2344.4
  unsprung_mass_front_kg: 40.0
  unsprung_mass_rear_kg: 40.0
  tyre_stiffness_front_n_per_m: 182087.0
  tyre_stiffness_rear_n_per_m: 182087.0
  spring_stiffness_front_n_per_m: 20984.8
  spring_stiffness_rear_n_per_m: 19121.7
  damper_front_n_s_per_m: 2400.0
  damper_rear_n_s_per_m: 2500.0
  cg_to_front_axle_m: 1.12
  cg_to_rear_axle_m: 1.51
  track_width_m: 1.44
# The test mass built from the parts (glider + engine + exhaust + gearbox + motor + pack + cargo); a
# scenario's `vehicle: {mass: {mode: fixed}}` keeps the ride section's masses instead (the study does).
mass:
  mode: built_up
  glider_kg: 592.4217687074829
  cargo_kg: 136.0
road_load:
  drag_coefficient: 0.335
  frontal_area_m2: 2.0
  air_density_kg_per_m3: 1.2
  wheel_radius_m: 0.282
  rolling_resistance_coefficient: 0.009
  wheel_inertia_kg_m2: 3.26391
  gravity_m_per_s2: 9.81
