"""The contract every road obeys.

A road is a frozen dataclass giving the vertical displacement under the tyre and its exact time
derivative as vectorised functions of time. Numeric fields named in ``batch_fields`` may be
arrays: ``simulate`` broadcasts them with the other components' parameters into a batch of
cases and evaluates one scalar copy of the road per distinct combination (``dataclasses.replace``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..exceptions import ParameterError


@dataclass(frozen=True)
class Road:
    """Base class of all roads; subclasses implement ``displacement`` and ``velocity``."""

    batch_fields: ClassVar[tuple[str, ...]] = ()
    citation: ClassVar[str] = ""
    """Where the road comes from ("" when it is generic)."""
    onset_field: ClassVar[str | None] = None
    """The field holding the time the road first leaves zero height (a step's or a bump's
    start); None for a road that moves from t = 0."""
    realisation_fields: ClassVar[tuple[str, ...]] = ()
    """The batch fields that select the road's realisation (a random road's seed and level):
    roads differing only in their other fields (the speed) share one generated profile, and the
    engine evaluates a batch's distinct roads grouped by these, so that each profile is made
    once however many speeds drive over it."""

    @functools.cached_property
    def _array_field(self) -> str | None:
        """The first batch field holding an array (the road is a batch of roads), or None;
        found once per road, since the per-case solvers evaluate a road at every stage."""
        return next((f for f in self.batch_fields if np.ndim(getattr(self, f)) > 0), None)

    def _scalar(self):
        """This road, refusing to be evaluated while a batch field holds an array."""
        name = self._array_field
        if name is not None:
            raise ParameterError(
                f"{type(self).__name__}: `{name}` is an array (a batch of roads); "
                "evaluate one road at a time, e.g. dataclasses.replace(road, "
                f"{name}=value), or let simulate() run the batch")
        return self

    def displacement(self, time) -> np.ndarray:
        """Road height under the tyre, positive up [m], at ``time`` [s] (array_like)."""
        raise NotImplementedError

    def velocity(self, time) -> np.ndarray:
        """Exact time derivative of ``displacement`` [m/s] at ``time`` [s] (array_like)."""
        raise NotImplementedError

    @property
    def max_frequency(self):
        """Highest frequency the road excites at the tyre [Hz] (float or array over the
        batch), which the simulation step must resolve; None for none beyond its breakpoints."""
        return None

    @property
    def onset(self):
        """Time the road first leaves zero height [s] (float or array over the batch); a run
        that ends before it never moves the car through the road."""
        return 0.0 if self.onset_field is None else getattr(self, self.onset_field)

    @property
    def natural_duration(self) -> float | None:
        """Duration the road naturally lasts [s] (used when ``simulate`` gets no duration)."""
        return None

    def breakpoints(self) -> tuple[float, ...]:
        """Times [s] where the road or one of its first derivatives is not smooth (the reference
        solver stops and restarts there); a zero-length rise is a jump. Empty for smooth roads."""
        return ()
