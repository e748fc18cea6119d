"""The fixed point of the Poincare map (prosim.analysis.poincare), its eigenvalues and the verdict.

The model: docs/model.md section 9.

The search is the walker's own forward iteration, accelerated (Anderson, depth ``ANDERSON_DEPTH``) once it
contracts below ``ACCEL_START``; Newton with a central-difference Jacobian is the fallback. A plain forward map
after a step of ``ACCEL_START`` or more (and the first map) is integrated at a looser tolerance, tied to that
step (``rough_settings``); every accelerated map, every map of the eigenvalues and of Newton, and the map that
ends the search are at the design's own.

The eigenvalues are Arnoldi's Ritz values of dP/dz at the converged fixed point, the Jacobian-vector products
central differences of step ``FD_STEP`` along unit vectors (``map_eigenvalues``), from a fixed start vector and
stopped by the Ritz residuals: the same computation at the same point whatever the path there, with a step large
enough that the integrator's step-size changes between nearby points do not move the result. dP/dz is
numerically of low rank (with feedback linearization the fast modes decay like exp(-T/eps): on the shipped
designs the second singular value is 1e-7..7e-4 of the first, the rest at the finite-difference noise), so two to
four products (4-8 maps) resolve the dominant eigenvalue where the full 7 x 7 central-difference Jacobian
(``map_jacobian``) takes 14.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from prosim.analysis.krylov import anderson as _anderson
from prosim.analysis.krylov import arnoldi, by_modulus
from prosim.analysis.poincare import MapResult, expand_state, poincare_map
from prosim.analysis.record import Reason, Verdict
from prosim.simulate.engines import StepFunction
from prosim.simulate.results import Fall, HybridTrajectory
from prosim.simulate.system import HybridSystem, SolverSettings

FORWARD_MAPS = 50
FORWARD_TOL = 1e-6
ACCEL_START = 1e-2
"""Forward maps are accelerated once the residual max|P(z) - z| is below this and shrinking: the walker is then
converging by its own dynamics, in the linear regime (on the shipped designs the residual falls by the dominant
eigenvalue each map from about 1e-1 down). Above it the iteration is the walker's own, with maps integrated at a
looser tolerance (``rough_settings``); a fall is reported only from a map at the design's tolerance."""
ANDERSON_DEPTH = 2
"""Past residuals (differences) Anderson's extrapolation uses; dP/dz has one or two modes above noise."""
ARNOLDI_START = np.array(
    [
        -0.6374073417045639,
        -0.4071115477147233,
        -0.4769651230273577,
        0.16757427151615736,
        -0.9189965662846524,
        0.4565139629644654,
        -0.2174675273449782,
    ]
)
"""Arnoldi's start vector: fixed (the eigenvalues depend on the fixed point only) and generic (it has a
component along every eigenvector; a vector of equal entries or a unit vector could miss one by symmetry). Drawn
once by ``np.random.default_rng(20261217).standard_normal(7)`` and written out, so that no random generator's
version can change it."""
SETTLE_TOL = 1e-2
"""``settle``'s tolerance: a healthy gait settled this far seeds the prosthetic search (whose own fixed point
lies ~0.1 away), so converging it further buys nothing: at 1e-3 the paper's P1-P4 took the same prosthetic
forward maps and 1-3 more healthy ones. A healthy gait still changing by less than this from step to step (a
slow drift, a small period-2 flip) also passes: it is only the prosthetic search's starting point."""
NEWTON_TOL = 1e-9
FORWARD_FINISH = 8
"""Most forward maps spent past FORWARD_TOL to reach NEWTON_TOL without Newton (whose Jacobian costs 14)."""
FORWARD_RATE = 0.8
"""Past FORWARD_TOL, forward maps go on only while each shrinks the residual at least this much."""
NEWTON_ITERATIONS = 20
FD_STEP = 1e-4
"""Central-difference step on z (rad, rad/s). The map is integrated with adaptive steps, so a change of z of any
size can change the step sequence, and P jumps by about the integrator's local error (1e-10..1e-9 at the
shipped rtol 1e-8); a difference quotient carries that jump divided by the step. ``python tools/eigen_step.py``:
when z moved by 1e-11 (what two search paths leave between their fixed points) the dominant eigenvalue moved by
4.0e-6 (S1), 9.2e-6 (P2) and 2.0e-8 (H1) at a step of 1e-6, by 1.0e-9, 3.6e-8 and 6.1e-9 at 1e-4, while the
truncation, h^2 |P'''| / 6, stays near 1e-8..1e-7 (the eigenvalue at 1e-4 and at 3e-4 differs by 1.7e-8 (H1),
6.0e-8 (P2) and 1.8e-7 (S1)). Every product is a
central difference: a forward one at this step is off by about h |P''| / 2, up to 6e-4 on the shipped designs
(|P''[v, v]| 0.4-12)."""
NEWTON_FD_STEP = 1e-6
"""The step of Newton's central-difference Jacobian. It only steers the search, whose stopping test is the
residual, so it stays what it was before ``FD_STEP`` became 1e-4, and with it the search and its fixed points:
on a design whose residual sits at the map's noise floor the Jacobian's step decides where Newton stalls (the
walking S2 sweep's design 284 stalled at 1.6e-9 against NEWTON_TOL 1e-9 with a step of 1e-4 and converged
with 1e-6)."""
ROUGH_RTOL = 1e-5
"""The loosest relative tolerance a plain forward map far from the fixed point is integrated with (see
``rough_settings``)."""
ROUGH_FACTOR = 1e-5
"""A rough map's relative tolerance is at most this times the residual of the last accepted point (the step that
led to the map's start), so a rough map is off by about 1e-5 of that step or a few times that (a map's error at
rtol 1e-5: 0.07 rtol at H1's fixed point, 0.02 at P1's). What it saves and changes, design by design: ``python
tools/rough_maps.py`` (docs/model.md section 9; with 1e-3, H1 took two maps more than with 1e-5)."""
ROUGH_ATOL_RATIO = 1e-2
"""A rough map's absolute tolerance: the design's scaled as its rtol is, but no larger than this times the rough
rtol unless the design's own is (so a design with a large atol against its rtol keeps its own: scaled, its
atol would switch the error control off)."""
SAFEGUARD = 1.0
"""An accelerated point is kept only if its residual is below ``SAFEGUARD`` x that of the point it came from;
otherwise (or if its map falls) the walker's own map from that point is taken and the history dropped."""


@dataclass(frozen=True)
class NewtonReport:
    """How the search went: forward maps, Newton iterations and the last residual max|P(z) - z|."""

    forward_maps: int
    iterations: int
    residual: float
    converged: bool
    message: str = ""
    accelerated: int = 0
    """Of ``forward_maps``, the maps from Anderson-extrapolated points."""
    rough: int = 0
    """Of ``forward_maps``, the maps at a looser tolerance than the design's (``rough_settings``)."""


@dataclass(frozen=True, kw_only=True)
class PeriodicOrbit:
    """The result of a fixed-point search on one design.

    ``verdict`` is ``stable`` | ``unstable`` | ``no_orbit`` | ``falls``; ``reason`` None, a fall code or
    ``newton_failed``; ``x_star`` (8,) the post-impact fixed point at the start of the first domain;
    ``eigenvalues`` (k,) of dP/dz at it (Arnoldi's Ritz values), by modulus descending; ``jacobian`` (7, 7) its
    Krylov projection; ``trajectory`` one period of the orbit, or the run up to the fall.
    """

    verdict: Verdict
    reason: Reason | None
    x_star: np.ndarray | None
    eigenvalues: np.ndarray
    jacobian: np.ndarray | None
    newton: NewtonReport
    trajectory: HybridTrajectory | None
    fall: Fall | None = None
    explanation: str = ""
    last_state: np.ndarray | None = None

    @property
    def spectral_radius(self) -> float | None:
        return float(np.max(np.abs(self.eigenvalues))) if self.eigenvalues.size else None

    @property
    def period(self) -> float | None:
        if self.trajectory is None or self.verdict not in ("stable", "unstable"):
            return None
        return float(sum(s.duration for s in self.trajectory.segments))


def rough_settings(settings: SolverSettings, residual: float) -> SolverSettings:
    """The settings of a plain forward map after a step of length ``residual`` (the last accepted point's
    max|P(z) - z|; inf: none yet): relative tolerance ``min(ROUGH_RTOL, ROUGH_FACTOR * residual)``, never tighter
    than the design's; the absolute tolerance scaled with it, at most ``ROUGH_ATOL_RATIO`` times that rtol unless
    the design's own is larger; ``settings`` itself once ``residual`` is below ``ACCEL_START``.

    An inexact fixed-point iteration: far from the fixed point a map need not be accurate to 1e-8 to show the
    walker where it goes (at rtol 1e-5 a period takes 0.38 (H1) and 0.33 (P1) of the RHS evaluations at 1e-8),
    while the map whose residual ends the search, and every map of the eigenvalues and of Newton, is at the
    design's own tolerance."""
    if residual < ACCEL_START:
        return settings
    rtol = max(settings.rtol, min(ROUGH_RTOL, ROUGH_FACTOR * residual))
    if rtol <= settings.rtol:
        return settings
    atol = min(settings.atol * rtol / settings.rtol, max(settings.atol, ROUGH_ATOL_RATIO * rtol))
    return dataclasses.replace(settings, rtol=rtol, atol=atol)


def _forward_map(
    system: HybridSystem, z: np.ndarray, settings: SolverSettings, step: StepFunction, residual: float
) -> tuple[MapResult, bool]:
    """P(z) at ``rough_settings(settings, residual)``, and whether it was at ``settings``. A rough map that falls is
    integrated again at ``settings``, so a fall is only ever reported from a map at the design's tolerance; a rough
    map that walks is not checked again (a start within the rough map's error of a fall can walk where the
    design's tolerance would fall, or the other way round, since the rough error moves the search's path)."""
    rough = rough_settings(settings, residual)
    if rough is not settings:
        result = poincare_map(system, z, rough, step)
        if result.z_next is not None:
            return result, False
    return poincare_map(system, z, settings, step), True


def _reason(result: MapResult) -> str:
    """The fall code of a map that fell."""
    assert result.fall is not None
    return result.fall.reason


class _Fell(Exception):
    def __init__(self, result: MapResult):
        super().__init__(result.fall)
        self.result = result


def map_jacobian(system, z, settings, step, h=FD_STEP) -> np.ndarray:
    """dP/dz (7, 7) by central differences with step ``h`` (raises _Fell if a perturbed map falls)."""
    columns = []
    for e in h * np.eye(z.size):
        plus, minus = _maps_or_fell(system, [z + e, z - e], settings, step)
        columns.append((plus - minus) / (2 * h))
    return np.column_stack(columns)


@dataclass(frozen=True)
class Eigen:
    """Arnoldi's result at a fixed point: ``eigenvalues`` (k,) the Ritz values by modulus descending,
    ``residuals`` (k,) their |J y - theta y|, ``jacobian`` (7, 7) the Krylov projection V H V^T of dP/dz (its
    eigenvalues are the Ritz values and 7 - k zeros), ``maps`` the Poincare maps spent."""

    eigenvalues: np.ndarray
    residuals: np.ndarray
    jacobian: np.ndarray
    maps: int


def map_eigenvalues(system, z, settings, step, h=FD_STEP, start=ARNOLDI_START) -> Eigen:
    """The dominant eigenvalues of dP/dz at ``z`` by Arnoldi (prosim.analysis.krylov.arnoldi), each product J v a
    central difference of step ``h`` along the unit vector v (two maps; raises _Fell if a perturbed map falls)."""
    maps = 0

    def product(_k: int, v: np.ndarray) -> np.ndarray:
        nonlocal maps
        plus, minus = _maps_or_fell(system, [z + h * v, z - h * v], settings, step)
        maps += 2
        return (plus - minus) / (2 * h)

    eigenvalues, residuals, projection = arnoldi(product, start)
    return Eigen(eigenvalues, residuals, projection, maps)


def _maps_or_fell(system, points, settings, step) -> list[np.ndarray]:
    """P at each of ``points`` (raises _Fell at the first that falls)."""
    out = []
    for z in points:
        result = poincare_map(system, z, settings, step)
        if result.z_next is None:
            raise _Fell(result)
        out.append(result.z_next)
    return out


def _sorted_eigenvalues(Jac: np.ndarray | Eigen) -> np.ndarray:
    """Eigenvalues by modulus descending: of a matrix, or an Arnoldi result's Ritz values."""
    return by_modulus(Jac.eigenvalues if isinstance(Jac, Eigen) else np.linalg.eigvals(Jac))


def settle(
    system: HybridSystem, z0: np.ndarray, settings: SolverSettings, step: StepFunction, tol: float = SETTLE_TOL
) -> np.ndarray | None:
    """Forward-iterate P from ``z0`` until max|P(z) - z| < ``tol`` (at most ``FORWARD_MAPS`` maps): that section
    point, or None if the walker falls or does not settle (an unstable or non-periodic gait is no seed). No
    Jacobian: a cheap starting point for another search, its maps rough as the search's are far from the fixed
    point (``rough_settings``)."""
    z = np.asarray(z0, dtype=float)
    res = float("inf")
    for _ in range(FORWARD_MAPS):
        z_next = _forward_map(system, z, settings, step, res)[0].z_next
        if z_next is None:
            return None
        res = float(np.max(np.abs(z_next - z)))
        z = z_next
        if res < tol:
            return z
    return None


def _forward_finishes(res: float, previous: float) -> bool:
    """Whether forward maps contracting as the last two did (|P(z) - z| from ``previous`` to ``res``) reach
    NEWTON_TOL within FORWARD_FINISH more maps."""
    rate = res / previous
    if not 0.0 < rate < FORWARD_RATE:
        return False
    return math.log(NEWTON_TOL / res) / math.log(rate) <= FORWARD_FINISH


def find_periodic_orbit(
    system: HybridSystem,
    z0: np.ndarray,
    settings: SolverSettings,
    step: StepFunction,
    progress: Callable[[str], None] | None = None,
) -> PeriodicOrbit:
    """Fixed point of P by forward iteration (Anderson-accelerated once it converges; Newton with backtracking
    where it stalls), its eigenvalues (``map_eigenvalues``) and verdict.

    Every run is bounded: at most ``FORWARD_MAPS`` forward maps (and one more at the design's tolerance when the
    last was rough) and ``NEWTON_ITERATIONS`` Newton steps, each domain integration at most
    ``settings.max_step_time`` of simulated time. ``rough`` counts the rough maps the search kept (a rough map
    that fell and was integrated again counts as the exact one).
    """
    say = progress or (lambda _msg: None)
    z = np.asarray(z0, dtype=float)
    empty = np.zeros(0, dtype=complex)

    def fell(result: MapResult, maps: int, its: int, res: float) -> PeriodicOrbit:
        f = result.fall
        assert f is not None  # called for maps that fell
        return PeriodicOrbit(
            verdict="falls",
            reason=f.reason,
            x_star=None,
            eigenvalues=empty,
            jacobian=None,
            newton=NewtonReport(maps, its, res, False, "the walker fell", accelerated, rough),
            trajectory=result.trajectory,
            fall=f,
            explanation=f.explanation,
        )

    # 1. forward iteration: the walker's own convergence, and where it falls if it does; once it contracts below
    # ACCEL_START, Anderson-accelerated (safeguarded: an extrapolated point that falls or does not lower the
    # residual is dropped for the walker's own map). A plain iteration past FORWARD_TOL goes on to NEWTON_TOL only
    # while the observed contraction gets there in at most FORWARD_FINISH more maps, else Newton takes over
    # Far from the fixed point (residual >= ACCEL_START) a plain forward map is integrated at a looser tolerance
    # (``rough_settings``); ``exact`` says whether the current point's map was at the design's own
    current, exact = _forward_map(system, z, settings, step, float("inf"))
    maps, accelerated, rough = 1, 0, int(not exact)
    if current.z_next is None:
        return fell(current, maps, 0, float("inf"))
    F = current.z_next - z
    res, previous = float(np.max(np.abs(F))), float("inf")
    say(f"forward map {maps}: |P(z) - z| = {res:.2e}")
    history = [(F, current.z_next)]
    while (res >= NEWTON_TOL or not exact) and maps < FORWARD_MAPS:
        accelerate = res < ACCEL_START and res < previous and len(history) >= 2
        if not accelerate and res < FORWARD_TOL and not _forward_finishes(res, previous):
            break
        candidate = _anderson(history) if accelerate else current.z_next
        if accelerate:
            trial, trial_exact = poincare_map(system, candidate, settings, step), True
        else:
            trial, trial_exact = _forward_map(system, candidate, settings, step, res)
        maps += 1
        accelerated += accelerate
        rough += not trial_exact
        if trial.z_next is None:
            if not accelerate:
                return fell(trial, maps, 0, res)
            history = history[-1:]
            continue
        F_trial = trial.z_next - candidate
        r_trial = float(np.max(np.abs(F_trial)))
        if accelerate and not r_trial < SAFEGUARD * res:
            history = history[-1:]
            continue
        z, current, F, res, previous, exact = candidate, trial, F_trial, r_trial, res, trial_exact
        history = [*history, (F, trial.z_next)][-(ANDERSON_DEPTH + 1) :]
        say(f"{'accelerated' if accelerate else 'forward'} map {maps}: |P(z) - z| = {res:.2e}")
    if not exact:  # the forward maps ran out far from the fixed point: Newton starts from an exact map
        current = poincare_map(system, z, settings, step)
        maps += 1
        if current.z_next is None:
            return fell(current, maps, 0, res)
        F = current.z_next - z
        res = float(np.max(np.abs(F)))
    # 2. Newton on F(z) = P(z) - z with a central-difference Jacobian and backtracking
    assert current.z_next is not None  # every accepted point's map struck
    its = 0
    message = ""
    while res >= NEWTON_TOL and its < NEWTON_ITERATIONS:
        its += 1
        try:
            Jac = map_jacobian(system, z, settings, step, h=NEWTON_FD_STEP)
        except _Fell as exc:
            message = f"a perturbed map fell ({_reason(exc.result)}) near z; Newton stopped"
            break
        try:
            dz = np.linalg.solve(Jac - np.eye(z.size), -F)
        except np.linalg.LinAlgError:
            message = "dP/dz - I is singular; Newton stopped"
            break
        lam = 1.0
        accepted = False
        while lam >= 1.0 / 64:
            trial = poincare_map(system, z + lam * dz, settings, step)
            if trial.z_next is not None:
                F_trial = trial.z_next - (z + lam * dz)
                r_trial = float(np.max(np.abs(F_trial)))
                if r_trial < res:
                    z, F, res, current, accepted = z + lam * dz, F_trial, r_trial, trial, True
                    break
            lam /= 2
        say(f"Newton {its}: |P(z) - z| = {res:.2e}")
        if not accepted:
            message = "no Newton step reduced the residual (backtracked to 1/64)"
            break
    converged = res < NEWTON_TOL
    report = NewtonReport(maps, its, res, converged, message, accelerated, rough)
    x_last = expand_state(z, system)
    if not converged:
        text = (
            f"no periodic orbit found: after {maps} forward maps and {its} Newton iterations the residual "
            f"max|P(z) - z| is {res:.3g} (needs < {NEWTON_TOL:g})" + (f"; {message}" if message else "")
        )
        return PeriodicOrbit(
            verdict="no_orbit",
            reason="newton_failed",
            x_star=None,
            eigenvalues=empty,
            jacobian=None,
            newton=report,
            trajectory=current.trajectory,
            explanation=text,
            last_state=x_last,
        )
    # 3. stability: Arnoldi at the converged fixed point, never Newton's last Jacobian (taken one step before it):
    # the same scheme at the same point whatever the path there, so the reported eigenvalues depend on the orbit
    # only (with Newton's, P2's radius differed in the 4th digit by path)
    try:
        eigen = map_eigenvalues(system, z, settings, step)
    except _Fell as exc:
        f = exc.result.fall
        assert f is not None  # _Fell carries a map that fell
        text = (
            f"an orbit exists but a perturbation of {FD_STEP:g} makes the walker fall ({f.reason}): treated as unstable"
        )
        return PeriodicOrbit(
            verdict="unstable",
            reason=f.reason,
            x_star=x_last,
            eigenvalues=empty,
            jacobian=None,
            newton=report,
            trajectory=current.trajectory,
            fall=f,
            explanation=text,
        )
    ev, Jac = _sorted_eigenvalues(eigen), eigen.jacobian
    radius = float(np.max(np.abs(ev)))
    verdict: Verdict = "stable" if radius < 1.0 else "unstable"
    text = f"a periodic walking gait with spectral radius {radius:.4f} " + (
        "< 1: perturbations die out step by step"
        if verdict == "stable"
        else ">= 1: perturbations grow, the gait is not self-correcting"
    )
    return PeriodicOrbit(
        verdict=verdict,
        reason=None,
        x_star=x_last,
        eigenvalues=ev,
        jacobian=Jac,
        newton=report,
        trajectory=current.trajectory,
        explanation=text,
        last_state=x_last,
    )
