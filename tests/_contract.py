"""What the SPEC states, written out here (not imported from the library), so that tests
comparing against it can catch a change in the library: the result-row fields
(``rows.ROW_FIELDS``), the check's JSON keys and the Eurostar axle loads."""

# SPEC §8 (the JSON example: train ... min_contact_force_axle), then the two fields that
# SPEC §10 adds to every row (contact law: filtered ratio, lift-off duration).
ROW_FIELDS_SPEC = [
    "train",
    "speed_kmh",
    "max_displacement",
    "max_acceleration",
    "min_contact_force_ratio",
    "max_contact_force_ratio",
    "min_contact_force_axle",
    "min_contact_force_ratio_filtered",
    "lift_off_duration",
]

# SPEC §16: rows of a run on a simply supported or continuous deck (a model with time
# histories) gain the load effects at the reading point, after the fields above.
FORCE_FIELDS_SPEC = ["max_bending_moment", "min_bending_moment", "max_shear_force"]

# SPEC §10, Eurocode check: the keys of `trainbridge check CASE.toml --json`, in order.
CHECK_KEYS_SPEC = [
    "damping",
    "modes",
    "max_speed_kmh",
    "max_acceleration",
    "acceleration_limit",
    "governing_train",
    "governing_speed_kmh",
    "phi_dyn",
    "checks",
    "pass",
]

# SPEC §4: Eurostar static axle loads [kN] of axles 1-24 (axles 25-48 repeat the pattern:
# ensemble 2 as ensemble 1, the rear power car as the front one); train mass 698.5 t.
EUROSTAR_AXLE_LOADS_KN_SPEC = (
    [153.8] * 4 + [152.1] * 2 + [141.9] * 2 + [143.3] * 12 + [140.5] * 2 + [111.0] * 2
)

# SPEC §5, HSLM-A1..A10 of EN 1991-2:2003 Annex E (Table E.1): number of intermediate
# coaches N, coach length D [m], bogie axle spacing d [m], axle load P [kN].
HSLM_A_SPEC = {
    1: (18, 18.0, 2.0, 170.0),
    2: (17, 19.0, 3.5, 200.0),
    3: (16, 20.0, 2.0, 180.0),
    4: (15, 21.0, 3.0, 190.0),
    5: (14, 22.0, 2.0, 170.0),
    6: (13, 23.0, 2.0, 180.0),
    7: (13, 24.0, 2.0, 190.0),
    8: (12, 25.0, 2.5, 190.0),
    9: (11, 26.0, 2.0, 210.0),
    10: (11, 27.0, 2.0, 210.0),
}

# SPEC §10: default cut-off of the low-pass filter of the contact force [Hz]. Source: the
# running-safety assessment of UIC 518 / EN 14363, where the vertical wheel force Q is
# assessed after a 20 Hz low-pass filter.
CONTACT_FILTER_HZ_SPEC = 20.0
