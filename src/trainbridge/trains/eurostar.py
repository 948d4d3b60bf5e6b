"""Eurostar interaction models: the detailed (DIM) and simplified (SIM) models of the paper.

Museros, Castillo-Linares & Alarcón (2004), §1, Fig. 3 and Table 1; data
of the paper's Table 1 (:mod:`trainbridge.trains.eurostar_data`).

DIM (paper Fig. 3): two conventional power cars (car-body on two bogies, centre
of gravity midway) and two ensembles of nine articulated passenger cars on
ten bogies each. Car-bodies and bogies are rigid bodies (bounce, pitch),
wheelsets point masses; primary suspensions between each wheelset and its
bogie, secondary suspensions between each bogie centre and the car-body
point (or articulation joint) above it. Power cars and passenger cars are
not coupled. Interpretations: bogie 1 of an ensemble takes the
first-car column of Table 1, bogies 2-9 the intermediate-car column, bogie
10 the last-car column; a bogie's secondary suspension takes that bogie's
column; the first car's secondary stiffness is 0.9e6 N/m.

The geometry (bogie centres) is that of :func:`trainbridge.trains.library.eurostar_bogie_centres`,
so the axle positions coincide with :func:`trainbridge.trains.library.eurostar`;
the static axle loads come out of the assembled model's statics and equal the
lever-rule loads of the library (153.8 kN x4, 152.1 x2, 141.9 x2, 143.3 x12,
140.5 x2, 111.0 x2 for axles 1-24).
"""

from __future__ import annotations

from . import eurostar_data as E
from .assembly import Assembly, articulated_ensemble, conventional_car


def eurostar_assembly(power=E.POWER_CAR, first=E.FIRST_CAR, intermediate=E.INTERMEDIATE_CAR,
                      last=E.LAST_CAR, name: str = "eurostar") -> Assembly:
    """The :class:`~trainbridge.trains.assembly.Assembly` of the Eurostar DIM.

    The four :class:`~trainbridge.trains.eurostar_data.CarData` columns of
    Table 1 may be replaced (e.g. with ``dataclasses.replace``) for
    parametric studies and limit-case tests; the geometry stays the paper's.
    """
    from .library import eurostar_bogie_centres

    centres = eurostar_bogie_centres()
    asm = Assembly(name)
    cars = [first] + [intermediate] * E.N_INTERMEDIATE + [last]
    bogies = [first] + [intermediate] * (E.N_INTERMEDIATE + 1) + [last]
    conventional_car(asm, "power1", centres["power1"][0], power)
    articulated_ensemble(asm, "ensemble1", centres["ensemble1"][0], cars, bogies)
    articulated_ensemble(asm, "ensemble2", centres["ensemble2"][0], cars, bogies)
    conventional_car(asm, "power2", centres["power2"][0], power)
    return asm


def eurostar_dim(**columns):
    """Eurostar detailed interaction model (paper Fig. 3, Table 1): a ``Vehicle``.

    48 wheelsets, 72 internal DOFs (per power car: car-body and two bogies,
    bounce and pitch; per ensemble: nine car-bodies pinned at eight joints,
    i.e. 10 independent DOFs, and ten bogies). Keyword arguments replace the
    data columns (see :func:`eurostar_assembly`).
    """
    return eurostar_assembly(**columns).build(model="dim")


def eurostar_sim(**columns):
    """Eurostar simplified interaction model derived from the DIM by the paper's rule (§1):

    each bogie's mass split into two half-bogie masses, one on each wheelset;
    primary suspensions kept; car-bodies and secondary suspensions dropped,
    their static weight moved onto the half-bogies (same static axle loads as
    the DIM). Half-bogies of 1100 kg (power cars, first car) and 1450 kg.
    """
    from .sim import sim_from_dim

    return sim_from_dim(eurostar_assembly(**columns))
