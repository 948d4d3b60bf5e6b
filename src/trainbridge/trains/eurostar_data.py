"""Eurostar data of the paper's Table 1 (Museros, Castillo-Linares & Alarcón 2004).

Values of the paper's Table 1. Interpretations (documented in docs/):

* each passenger ensemble has 10 bogies; bogie 1 (front of the first car)
  takes the first-car bogie data, bogies 2-9 (articulations) the intermediate
  data, bogie 10 (rear of the last car) the last-car data;
* a bogie's secondary suspension takes that bogie's column;
* the first car's secondary stiffness, OCR'd "0.9·10?", is read 0.9e6 N/m.

All units SI: m, kg, kg m^2, N/m, N s/m.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CarData:
    """One column of Table 1."""

    front_arm: float  # L1: car-body CG to front bogie centre [m]
    rear_arm: float  # L2: car-body CG to rear bogie centre [m]
    wheelbase: float  # b: distance between the two axles of a bogie [m]
    body_mass: float  # [kg]
    body_inertia: float  # pitch inertia about the CG [kg m^2]
    bogie_mass: float  # [kg]
    bogie_inertia: float  # [kg m^2]
    wheelset_mass: float  # [kg]
    primary_stiffness: float  # per axle [N/m]
    primary_damping: float  # per axle [N s/m]
    secondary_stiffness: float  # per bogie [N/m]
    secondary_damping: float  # per bogie [N s/m]


POWER_CAR = CarData(7.0, 7.0, 3.0, 51500.0, 1.05e6, 2200.0, 1900.0, 1700.0,
                    2.6e6, 1.2e4, 3.26e6, 9e4)
FIRST_CAR = CarData(5.448, 13.252, 3.0, 35860.0, 1.658e6, 2200.0, 1900.0, 1700.0,
                    2.6e6, 1.2e4, 0.9e6, 2e4)
INTERMEDIATE_CAR = CarData(8.926, 9.774, 3.0, 22525.0, 8.110e5, 2900.0, 2508.0, 1900.0,
                           2.0e6, 1.2e4, 0.58e6, 2e4)
LAST_CAR = CarData(10.99, 7.71, 3.0, 27122.0, 1.254e6, 2900.0, 2508.0, 1900.0,
                   1.32e6, 1.2e4, 0.25e6, 2e4)

N_INTERMEDIATE = 7
"""Intermediate passenger cars per ensemble."""

GAP_POWER_PASSENGER = 3.275
"""Distance between the nearest wheels of a power car and a passenger car [m]."""

GAP_ENSEMBLES = 3.52
"""Distance between the last wheel of ensemble 1 and the first of ensemble 2 [m]."""


def ensemble_cars() -> list[CarData]:
    """The nine cars of one passenger ensemble, front to rear."""
    return [FIRST_CAR] + [INTERMEDIATE_CAR] * N_INTERMEDIATE + [LAST_CAR]


def ensemble_bogies() -> list[CarData]:
    """The data column each of the ten bogies of an ensemble takes."""
    return [FIRST_CAR] + [INTERMEDIATE_CAR] * (N_INTERMEDIATE + 1) + [LAST_CAR]
