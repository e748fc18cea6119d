"""The engines behind one interface: each integrates a domain to its edge and evaluates the closed loop.

``compiled`` (the default) is the C engine of prosim.simulate.compiled, loaded on first use (and built then if
this engine's build is not in the cache); ``reference`` runs the same model, control law and hybrid edge under
scipy's solvers (prosim.simulate.reference), the oracle the compiled engine is tested against.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol, get_args

import numpy as np

from prosim.simulate.results import DomainSegment
from prosim.simulate.system import Domain, SolverSettings

EngineName = Literal["compiled", "reference"]
ENGINE_NAMES: tuple[EngineName, ...] = get_args(EngineName)


class StepFunction(Protocol):
    """One domain from its post-impact state ``x0`` (8,) to its guard or a fall; ``drop`` lowers the ground
    below the stance foot for this step (m; a step down)."""

    def __call__(
        self, domain: Domain, x0: np.ndarray, settings: SolverSettings, *, drop: float = 0.0
    ) -> DomainSegment: ...


class ClosedLoop(Protocol):
    """Torques (N, 4) N m and accelerations (N, 4) rad/s^2 of a domain's closed loop at the states ``xs`` (N, 8),
    ``step`` (N_STEP,) what the step's start fixed (prosim.control.law.step_start; a ``DomainSegment``'s
    ``step``)."""

    def __call__(self, domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


class ContactAlong(Protocol):
    """``ClosedLoop``'s torques and accelerations and, at each state, the ground force and the swing foot's
    height and speed (N, N_CONTACT; columns as prosim.model.ground)."""

    def __call__(
        self, domain: Domain, xs: np.ndarray, step: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class Engine:
    """An engine by name: its step function, its closed loop and its contact kernel (each engine's own, so that
    the reference path stays an oracle that never runs the C engine)."""

    name: EngineName
    step: StepFunction
    closed_loop_along: ClosedLoop
    contact_along: ContactAlong


def _compiled_step(domain: Domain, x0: np.ndarray, settings: SolverSettings, *, drop: float = 0.0) -> DomainSegment:
    from prosim.simulate import compiled  # imported on first use: the engine is loaded (or built) then

    return compiled.integrate_domain(domain, x0, settings, drop=drop)


def _compiled_closed_loop(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from prosim.simulate import compiled

    return compiled.closed_loop_along(domain, xs, step)


def _compiled_contact(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from prosim.simulate import compiled

    return compiled.contact_along(domain, xs, step)


def _reference_step(domain: Domain, x0: np.ndarray, settings: SolverSettings, *, drop: float = 0.0) -> DomainSegment:
    from prosim.simulate import reference

    return reference.integrate_domain(domain, x0, settings, drop=drop)


def _reference_closed_loop(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from prosim.simulate import reference

    return reference.closed_loop_along(domain, xs, step)


def _reference_contact(domain: Domain, xs: np.ndarray, step: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from prosim.simulate import reference

    return reference.contact_along(domain, xs, step)


ENGINES: dict[str, Engine] = {
    "compiled": Engine("compiled", _compiled_step, _compiled_closed_loop, _compiled_contact),
    "reference": Engine("reference", _reference_step, _reference_closed_loop, _reference_contact),
}
"""The engines by name."""


def get_engine(name: str) -> Engine:
    """The engine called ``name``; a ``ValueError`` naming the choices for any other name."""
    try:
        return ENGINES[name]
    except KeyError:
        raise ValueError(f"unknown engine {name!r}; choose one of {', '.join(ENGINE_NAMES)}") from None


CompileForecast = Literal["loads", "compiles"]
"""What this process will do for the compiled engine: load its build from the cache (milliseconds), or build it
with the machine's C compiler first (a few seconds, once per engine version: every checkout and install of the
same engine shares the build, prosim.simulate.build)."""


def compile_forecast() -> CompileForecast:
    """Whether this process will build the compiled engine (its build for these sources is not in the cache)."""
    from prosim.simulate import build

    return "loads" if build.is_built() else "compiles"


def warm_compiled() -> None:
    """Build (if needed) and load the compiled engine in this process."""
    from prosim.simulate import compiled

    compiled.warm_up()
