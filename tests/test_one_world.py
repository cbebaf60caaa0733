"""One model of the world: one frame, one wind, one circle and one polygon area, one unit
system class in the whole package; the ground station re-exports dynamics' objects."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import parafsi
import parafsi.dynamics as dyn
import parafsi.groundstation as gs
import parafsi.units as units

ONE_OF_EACH = {"LocalFrame": "parafsi.dynamics.geodesy", "WindProfile": "parafsi.dynamics.wind",
               "CircleArea": "parafsi.dynamics.decision",
               "PolygonArea": "parafsi.dynamics.decision", "UnitSystem": "parafsi.units"}


def test_each_class_is_defined_once():
    found: dict[str, set[str]] = {name: set() for name in ONE_OF_EACH}
    for info in pkgutil.walk_packages(parafsi.__path__, "parafsi."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if name in found and inspect.isclass(obj):
                found[name].add(obj.__module__)
    assert found == {k: {v} for k, v in ONE_OF_EACH.items()}


def test_the_ground_station_uses_dynamics_objects():
    assert gs.LocalFrame is dyn.LocalFrame
    assert gs.WindProfile is dyn.WindProfile
    assert gs.CircleArea is dyn.CircleArea and gs.PolygonArea is dyn.PolygonArea
    assert gs.read_landing_area is dyn.read_landing_area
    from parafsi.groundstation import wind as gw
    assert gw.read_profile_text is dyn.read_profile_text
    assert gw.PROFILE_READERS is dyn.wind.PROFILE_READERS
    import parafsi.lsdyna_decks as L
    import parafsi.postprocess as P
    assert L.UnitSystem is P.UnitSystem is units.UnitSystem
