"""semiactive: damping control in semi-active car suspensions.

    import semiactive as sa
    car = sa.parameter_set("goszczak2020")
    result = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=2200.0),
                         sa.control.SignSwitching(), sa.roads.Chirp(), dt=1e-3)
"""

__version__ = "0.1.0"

from ._compiled import keyed_numba_cache

with keyed_numba_cache():  # every numba cache of the package is keyed on its whole source
    from . import chambers, control, dampers, hydraulics, indicators, iso8608, metrics, roads
    from .exceptions import IncompatibleComponentsError, ParameterError, SimulationError
    from .parameter_sets import parameter_set, parameter_sets
    from .result import Result
    from .simulate import simulate
    from .vehicle import QuarterCar, damping_for_gamt, gamt

__all__ = [
    "QuarterCar", "parameter_set", "parameter_sets", "gamt", "damping_for_gamt", "simulate",
    "Result", "chambers", "control", "dampers", "hydraulics", "indicators", "iso8608", "metrics",
    "roads",
    "ParameterError", "IncompatibleComponentsError",
    "SimulationError", "__version__",
]
