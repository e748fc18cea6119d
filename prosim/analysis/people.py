"""The model's loads beside what people do when they walk on level ground (docs/limits.md, "Against people").

A walker can be stable and keep every judged limit while its joints and the ground carry loads that no person,
and no device the size of a person's joint, produces: a stable orbit is not a good gait because its eigenvalues
are. Each quantity here is the model's largest value over the period outside the post-impact window (where
the limits are judged), beside a published value for able-bodied level walking at a self-selected speed
(``REFERENCES``), their ratio, and whether the model asks at least ``BEYOND`` times that; for the joints and
the ground, also the same peak from ``SETTLED_EPS`` controller time constants after each impact (``settled``),
when the outputs' post-impact transient has died out, which tells the steady gait's demand from the impact's
tail.

Signs (docs/limits.md, docs/metrics.md): u0 < 0 plantarflexes a stance ankle (it moves the centre of pressure
towards the toes: x_cop = -u0 / Fz); a knee is flexed at q < 0, so u > 0 is an extensor moment; the model has
one hip torque, between the thighs, where a person has two hips (the stance hip extending while the swing hip
flexes), so the hip's moment is compared by magnitude (each hip carries |u2|), and its power u2 dq2, which is
the two hips' powers summed (dq2 is the thighs' relative rate), with two people's hips (2 x 1.5 W/kg). A
passive prosthetic ankle is no actuator and is left out.

The settled peaks start at 5 eps after each impact, where the outputs' error has decayed to a few percent of
its post-impact value; where that value was tens of times people's (the paper's designs, unblended), a few
percent of it is still above people's, so a settled peak at the settled time's start can be the transient's
tail (H3's sound ankle: 1.57 N m/kg at 105 ms, 0.22 by 150 ms; a physics review). ``settled_time_s`` says
where it is.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from prosim.analysis.contact import PeriodContact
from prosim.analysis.dense import DenseSegment
from prosim.analysis.joints import joint_name
from prosim.analysis.record import GaitMetrics, PeopleLoad, PeopleSummary
from prosim.config.design import JOINT_NAMES
from prosim.control.law import ALPHA, EPS
from prosim.model.parameters import GRAVITY
from prosim.simulate.results import HybridTrajectory
from prosim.simulate.system import Domain, HybridSystem

__all__ = [
    "BEYOND",
    "REFERENCES",
    "SETTLED_EPS",
    "Reference",
    "beyond_people",
    "compare_with_people",
    "joint_words",
    "settle_time",
    "summary",
]

WINTER = (
    "Winter 2009, Biomechanics and Motor Control of Human Movement, 4th ed., ch. 5-6 (moments, powers); Winter 1991,"
    " The Biomechanics and Motor Control of Human Gait, 2nd ed. (natural cadence)"
)
FRICTION = "Burnfield & Powers 2006, Ergonomics 49(10):982-995 (required friction in level walking)"
COLLINS = "Collins, Ruina, Tedrake & Wisse 2005, Science 307:1082 (their estimate for people, not a range)"
SADEGHI = "Sadeghi, Allard, Prince & Labelle 2000, Gait & Posture 12:34-45 (symmetry of able-bodied gait, a review)"


@dataclass(frozen=True)
class Reference:
    """What people do: ``people`` (``units``) for ``words``, the upper end of the typical range of able-bodied
    level walking at a self-selected speed, from ``source``; ``joints`` the kind of joint it applies to
    (``ankle``, ``knee``, ``hip``), or ``ground`` / ``walker``."""

    words: str
    joints: str
    people: float
    units: str
    source: str


REFERENCES: Mapping[str, Reference] = MappingProxyType(
    {
        "plantarflexor_moment": Reference("plantarflexor moment", "ankle", 1.5, "N m/kg", WINTER),
        "dorsiflexor_moment": Reference("dorsiflexor moment", "ankle", 0.2, "N m/kg", WINTER),
        "positive_power": Reference("power generated", "ankle", 4.0, "W/kg", WINTER),
        "extensor_moment": Reference("extensor moment", "knee", 1.0, "N m/kg", WINTER),
        "flexor_moment": Reference("flexor moment", "knee", 0.5, "N m/kg", WINTER),
        "power": Reference("|power|", "knee", 2.0, "W/kg", WINTER),
        "moment": Reference("|moment|", "hip", 1.0, "N m/kg", WINTER),
        "hip_power": Reference("|power| (both hips)", "hip", 3.0, "W/kg", WINTER),
        "vertical_force": Reference("vertical ground force", "ground", 1.3, "x body weight", WINTER),
        "horizontal_force": Reference("horizontal ground force", "ground", 0.25, "x body weight", WINTER),
        "friction": Reference("friction needed |Fx|/Fz (where Fz > 0.1 body weight)", "ground", 0.25, "", FRICTION),
        "cost_of_transport": Reference("cost of transport (positive work)", "walker", 0.05, "", COLLINS),
        "step_duration_asymmetry": Reference("step duration asymmetry |SI|", "walker", 10.0, "%", SADEGHI),
    }
)
"""The published values, by quantity. Moments and powers per kilogram of body mass, forces per body weight; the
upper end of each typical range (people vary by about a fifth, and faster walking raises powers most)."""
BEYOND = 2.0
"""A load is beyond what people do at this many times the reference: past people's spread and their faster
walking, not a matter of a person or a speed."""
SETTLED_EPS = 5.0
"""The settled peaks start this many controller time constants (``controller.eps``) after each impact, where
the outputs' error has decayed to a few percent of its post-impact value (t/eps = 5: (1 + 5) e^-5 = 0.04 for
the critically damped outputs)."""

FRICTION_LOAD = 0.1
"""The friction needed is compared where the foot carries more than this share of body weight, as the
required-friction literature computes it (|Fx|/Fz spikes without meaning as Fz falls to 0; where it does the
judged check ``slips`` still holds the foot to the design's coefficient)."""

_Series = Callable[[np.ndarray, np.ndarray], np.ndarray]
_JOINT_QUANTITIES: Mapping[str, tuple[tuple[str, _Series], ...]] = MappingProxyType(
    {
        "ankle": (
            ("plantarflexor_moment", lambda u, p: -u),
            ("dorsiflexor_moment", lambda u, p: u),
            ("positive_power", lambda u, p: p),
        ),
        "knee": (
            ("extensor_moment", lambda u, p: u),
            ("flexor_moment", lambda u, p: -u),
            ("power", lambda u, p: np.abs(p)),
        ),
        "hip": (("moment", lambda u, p: np.abs(u)), ("hip_power", lambda u, p: np.abs(p))),
    }
)
_RANK = {name: k for k, name in enumerate((*JOINT_NAMES, "ground"))}
"""The order of the loads' joints: the design's joint order, then the ground."""
_QUANTITY_RANK = {quantity: k for k, quantity in enumerate(REFERENCES)}


@dataclass
class _Peak:
    value: float = -np.inf
    settled: float = -np.inf
    settled_after: float = 0.0  # s after the settled time's start, where the settled peak is
    domain: str = ""
    time: float = 0.0
    share: float = 0.0

    def add(self, values: np.ndarray, t: np.ndarray, window: float, settle: float, domain: str, duration: float):
        outside = t >= window
        if not outside.any():
            return
        k = int(np.argmax(np.where(outside, values, -np.inf)))
        if values[k] > self.value:
            self.value, self.domain, self.time, self.share = float(values[k]), domain, float(t[k]), t[k] / duration
        late = t >= settle
        if late.any():
            k_late = int(np.argmax(np.where(late, values, -np.inf)))
            if values[k_late] > self.settled:
                self.settled, self.settled_after = float(values[k_late]), float(t[k_late] - settle)


def settle_time(domain: Domain, window: float) -> float:
    """When the settled peaks start in a step of ``domain`` (s after its impact): ``SETTLED_EPS`` controller time
    constants, and never inside the post-impact ``window``."""
    return max(window, SETTLED_EPS * float(domain.ctrl[EPS]))


def compare_with_people(
    system: HybridSystem,
    traj: HybridTrajectory,
    fine: tuple[DenseSegment, ...],
    contact: PeriodContact,
    metrics: GaitMetrics,
    window: float,
) -> tuple[PeopleLoad, ...]:
    """The period's loads beside people's (``REFERENCES``): each actuated joint's, the ground's, the walker's
    cost of transport; in the order of ``REFERENCES`` by joint (``JOINT_NAMES``' order), then the ground's."""
    mass = metrics.body_mass_kg
    weight = mass * GRAVITY
    names = [d.name for d in system.domains]
    peaks: dict[tuple[str, str], _Peak] = {}
    powered = any(d.ctrl[ALPHA] != 0.0 for d in system.domains)
    for seg, d, c in zip(traj.segments, fine, contact.stance, strict=True):
        domain = system.domains[names.index(seg.domain)]
        settle = settle_time(domain, window)

        def add(quantity: str, joint: str, values: np.ndarray, t: np.ndarray, settle=settle, seg=seg) -> None:
            peak = peaks.setdefault((quantity, joint), _Peak())
            peak.add(values, t, window, settle, seg.domain, seg.duration)

        for j in range(4):
            joint = joint_name(system, domain, j)
            if joint == "prosthetic_ankle" and not powered:
                continue
            u, p = d.u[:, j] / mass, d.u[:, j] * d.dq[:, j] / mass
            for quantity, series in _JOINT_QUANTITIES[joint.removeprefix("prosthetic_")]:
                add(quantity, joint, series(u, p), d.t)
        loaded = c.fz > FRICTION_LOAD * weight
        add("vertical_force", "ground", c.fz / weight, c.t)
        add("horizontal_force", "ground", np.abs(c.fx) / weight, c.t)
        add("friction", "ground", np.where(loaded, c.friction, -np.inf), c.t)
    rows = sorted(peaks.items(), key=lambda kv: (_RANK[kv[0][1]], _QUANTITY_RANK[kv[0][0]]))
    loads = [_load(quantity, joint, peak) for (quantity, joint), peak in rows if np.isfinite(peak.value)]
    loads.append(_whole_period("cost_of_transport", metrics.effort.cost_of_transport))
    if system.kind == "prosthetic":  # a healthy walker's two steps are one: symmetric by construction
        loads.append(_whole_period("step_duration_asymmetry", abs(metrics.symmetry.heel_strike_step_duration_pct)))
    return tuple(loads)


def _whole_period(quantity: str, value: float) -> PeopleLoad:
    """A load of the whole period (no step, no time, no settled value)."""
    ref = REFERENCES[quantity]
    return PeopleLoad(
        quantity=quantity,
        joint="walker",
        words=ref.words,
        units=ref.units,
        model=value,
        settled=None,
        settled_after_s=None,
        people=ref.people,
        ratio=value / ref.people,
        beyond=value >= BEYOND * ref.people,
        domain=None,
        time_s=None,
        step_pct=None,
    )


def _load(quantity: str, joint: str, peak: _Peak) -> PeopleLoad:
    ref = REFERENCES[quantity]
    return PeopleLoad(
        quantity=quantity,
        joint=joint,
        words=ref.words,
        units=ref.units,
        model=peak.value,
        settled=peak.settled if np.isfinite(peak.settled) else None,
        settled_after_s=peak.settled_after if np.isfinite(peak.settled) else None,
        people=ref.people,
        ratio=peak.value / ref.people,
        beyond=peak.value >= BEYOND * ref.people,
        domain=peak.domain,
        time_s=peak.time,
        step_pct=100.0 * peak.share,
    )


def summary(loads: tuple[PeopleLoad, ...]) -> PeopleSummary | None:
    """The loads in a few numbers (``PeopleSummary``), None without loads."""
    if not loads:
        return None
    worst = max(loads, key=lambda load: load.ratio)
    settled = [load.settled / load.people for load in loads if load.settled is not None]
    return PeopleSummary(
        worst=f"{worst.joint} {worst.quantity}",
        worst_ratio=worst.ratio,
        worst_settled_ratio=max(settled) if settled else None,
        beyond=sum(load.beyond for load in loads),
    )


def joint_words(joint: str, prosthetic: bool) -> str:
    """A joint in words beside people's: a prosthetic walker's human ankle and knee are the sound ones."""
    if joint in ("ground", "walker"):
        return ""
    return ("sound " if prosthetic and joint in ("ankle", "knee") else "") + joint.replace("_", " ")


def load_label(joint: str, words: str, prosthetic: bool) -> str:
    """A load's name in words: its joint's (``joint_words``) before the quantity's ``words``."""
    who = joint_words(joint, prosthetic)
    return f"{who} {words}" if who else words


def beyond_people(loads: tuple[PeopleLoad, ...], prosthetic: bool = False, most: int = 3) -> str:
    """The loads at least ``BEYOND`` times people's, the largest ratios first (at most ``most``), with their
    settled values, in words; "" when none is."""
    over = sorted((load for load in loads if load.beyond), key=lambda load: -load.ratio)
    if not over:
        return ""
    parts = []
    for load in over[:most]:
        units = f" {load.units}" if load.units else ""
        times = f"{load.ratio:.0f}x" if load.ratio >= 10 else f"{load.ratio:.1f}x"
        settled = "" if load.settled is None else f", settled {load.settled:.3g}"
        name = load_label(load.joint, load.words, prosthetic)
        parts.append(f"{name} {load.model:.3g}{units} ({times} people's {load.people:g}{settled})")
    more = f" and {len(over) - most} more" if len(over) > most else ""
    return (
        f"Its loads are beyond what people do (at least {BEYOND:g}x): "
        + "; ".join(parts)
        + more
        + " (docs/limits.md, Against people)"
    )
