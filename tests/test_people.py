"""The model's loads beside people's (prosim.analysis.people; docs/limits.md, "Against people")."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from prosim.analysis.people import BEYOND, REFERENCES, settle_time
from prosim.analysis.record import RunRecord
from prosim.analysis.run import simulate_design
from prosim.config import resolve_design
from prosim.render.tables import people_table
from prosim.simulate.system import joint_name

ROOT = Path(__file__).resolve().parents[1]
S1 = ROOT / "designs" / "walking" / "S1.yaml"  # powered prosthetic ankle: stable and feasible
H3 = ROOT / "designs" / "paper" / "H3.yaml"  # healthy: stable and feasible
P1 = ROOT / "designs" / "paper" / "P1.yaml"  # passive prosthetic ankle


@pytest.fixture(scope="module")
def s1():
    return simulate_design(resolve_design(S1))


@pytest.fixture(scope="module")
def h3():
    return simulate_design(resolve_design(H3))


def _load(run, quantity, joint):
    (load,) = [x for x in run.record.people if (x.quantity, x.joint) == (quantity, joint)]
    return load


_BY_HAND = {  # each joint's quantities from its torque u and power p = u dq per kg, written out apart
    "ankle": (
        ("plantarflexor_moment", lambda u, p: -u),
        ("dorsiflexor_moment", lambda u, p: u),
        ("positive_power", lambda u, p: p),
    ),
    "knee": (("extensor_moment", lambda u, p: u), ("flexor_moment", lambda u, p: -u), ("power", lambda u, p: abs(p))),
    "hip": (("moment", lambda u, p: abs(u)), ("hip_power", lambda u, p: abs(p))),
}


def test_each_joint_peak_is_the_signed_torque_outside_the_window_computed_apart(s1):
    """The comparison's peaks against the fine grid's torques and powers read independently, for every joint of
    the powered walker S1 (sound and prosthetic ankle and knee, the hips): per kg, signed (u0 > 0 a dorsiflexor
    moment, u > 0 at a knee an extensor one), the power u dq, outside the window and from the settled time on."""
    m = s1.record.metrics
    window, mass = m.window_s, m.body_mass_kg
    expected = {}
    for _seg, d, dom in zip(s1.orbit.trajectory.segments, s1.dense, s1.system.domains, strict=True):
        out, late = d.t >= window, d.t >= settle_time(dom, window)
        for j in range(4):
            joint = joint_name(s1.system.kind, dom.stance_leg, dom.swing_leg, j)
            u, p = d.u[:, j] / mass, d.u[:, j] * d.dq[:, j] / mass
            for quantity, series in _BY_HAND[joint.removeprefix("prosthetic_")]:
                values = series(u, p)
                best = expected.get((quantity, joint), (-np.inf, -np.inf))
                expected[quantity, joint] = (max(best[0], values[out].max()), max(best[1], values[late].max()))
    assert len(expected) == 2 * 3 + 2 * 3 + 2, "two ankles and two knees of three quantities, the hips' two"
    for (quantity, joint), (value, settled) in expected.items():
        load = _load(s1, quantity, joint)
        assert load.model == pytest.approx(value, rel=1e-12) and load.settled == pytest.approx(settled, rel=1e-12)
        assert load.settled <= load.model and load.ratio == pytest.approx(load.model / REFERENCES[quantity].people)
        assert load.beyond == (load.ratio >= BEYOND)


def test_a_dorsiflexor_moment_puts_the_centre_of_pressure_behind_the_ankle(s1):
    """The sign convention tied to the ground force: at the sound ankle's largest dorsiflexor moment (u0 > 0)
    the centre of pressure -u0 / Fz lies behind the ankle; at its largest plantarflexor one, ahead of it."""
    names = [d.name for d in s1.system.domains]
    for quantity, sign in (("dorsiflexor_moment", -1.0), ("plantarflexor_moment", 1.0)):
        load = _load(s1, quantity, "ankle")
        c = s1.contact.stance[names.index(load.domain)]
        k = int(np.argmin(np.abs(c.t - load.time_s)))
        assert np.sign(c.cop[k]) == sign, (quantity, c.cop[k])


def test_a_stable_feasible_gait_with_loads_beyond_peoples_says_so(h3, s1):
    """H3 and walking S1 are stable and keep every judged limit, yet their knees and ankles carry many times a
    person's loads in the impact's transient: the explanation says so, with the largest ratios first."""
    for run in (h3, s1):
        assert run.record.verdict == "stable"
        over = sorted((x for x in run.record.people if x.beyond), key=lambda x: -x.ratio)
        assert over and f"Its loads are beyond what people do (at least {BEYOND:g}x)" in run.record.explanation
        assert f"{over[0].model:.3g}" in run.record.explanation
    # the largest first, as a designer reads them (python -c printing the explanations, 2026-12-18)
    assert "sound ankle dorsiflexor moment 6.73 N m/kg (34x people's 0.2, settled 2.89); prosthetic ankle" in (
        s1.record.explanation
    )
    assert (
        "ankle dorsiflexor moment 25.8 N m/kg (129x people's 0.2, settled 1.57); knee |power|" in h3.record.explanation
    )
    assert _load(h3, "extensor_moment", "knee").ratio > 10  # 15.6 N m/kg against people's 1
    assert _load(h3, "extensor_moment", "knee").settled < 0.1 * _load(h3, "extensor_moment", "knee").model
    cot = _load(h3, "cost_of_transport", "walker")
    assert cot.model == pytest.approx(h3.record.metrics.effort.cost_of_transport) and cot.domain is None


def test_a_passive_ankle_is_no_actuator_to_compare():
    p1 = simulate_design(resolve_design(P1))
    joints = {x.joint for x in p1.record.people}
    assert "prosthetic_ankle" not in joints and {"ankle", "knee", "hip", "prosthetic_knee", "ground"} <= joints


def test_the_comparison_reads_back_from_result_json_and_an_older_file_reads_without_it(s1):
    doc = s1.record.to_json()
    assert RunRecord.from_json(doc).people == s1.record.people
    del doc["people"]  # a result.json written before the comparison
    assert RunRecord.from_json(doc).people == ()


def test_the_table_fits_80_columns_and_marks_the_loads_beyond_peoples(s1):
    console = Console(record=True, width=80)
    console.print(people_table(s1))
    text = console.export_text()
    assert max(len(line) for line in text.splitlines()) <= 80
    first = [str(cell) for cell in people_table(s1).columns[0].cells]
    assert "sound ankle dorsiflexor moment (N m/kg)" in first and "vertical ground force (x weight)" in first
    assert "from 100 ms" in text  # 5 x eps 0.02 s


def test_every_reference_is_in_the_docs_with_its_value_and_source():
    """docs/limits.md's table of people's values is REFERENCES (one source of truth, checked here)."""
    text = (ROOT / "docs" / "limits.md").read_text()
    section = text[text.index("## Against people") :]
    for quantity, ref in REFERENCES.items():
        row = next((line for line in section.splitlines() if line.startswith(f"| `{quantity}`")), None)
        assert row is not None, quantity
        cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", row.strip().strip("|"))]
        assert cells[1] == ref.joints and cells[2] == ref.words and float(cells[3]) == ref.people, row
        assert cells[4] == (ref.units or "-") and re.sub(r"\W", "", ref.source.split(",")[0]) in re.sub(
            r"\W", "", cells[5]
        )


def test_the_contact_table_says_what_the_post_impact_window_asks_of_the_ground(s1):
    """Walking S1 is judged feasible from 10 ms after each impact; inside the window its feet need friction 1.85
    (HU) and 1.45 (PR), above the 0.6 limit: the contact table says so (it showed only the judged part)."""
    from prosim.render.tables import window_note

    note = window_note(s1)
    hu, pr = s1.record.contact
    assert hu.max_friction is not None and pr.max_friction is not None
    assert note == (
        f"in the first 10 ms after each impact (reported, not judged): HU friction {hu.max_friction:.2f}; "
        f"PR friction {pr.max_friction:.2f}"
    )
    assert hu.max_friction > 0.6 > (hu.max_friction_outside or 0.0)


def test_a_stable_gait_says_until_when_its_limits_break_and_that_window_breaks_it(s1):
    """Walking S1's foot needs more friction than 0.6 until 9.12 ms after the PR impact (its window is 10 ms):
    said in the explanation, and true: judged with a window just longer the gait stays stable, with exactly that
    window it slips."""
    from prosim.analysis.feasibility import limits_broken_until
    from tests.physics import design_variant

    until = limits_broken_until(s1.contact, s1.resolved.design.limits)
    assert 0.008 < until < 0.01
    assert f"The judged contact limits break until {1000 * until:.2f} ms after an impact" in s1.record.explanation
    longer = simulate_design(design_variant(S1, limits={"post_impact_window": until + 1e-5}), metrics=False)
    equal = simulate_design(design_variant(S1, limits={"post_impact_window": until}), metrics=False)
    assert longer.record.verdict == "stable"
    assert equal.record.verdict == "infeasible" and equal.record.reason == "slips"


def test_the_hip_power_is_both_hips_and_the_settled_peak_says_where_it_is(h3, s1):
    """u2 dq2, the one hip torque times the thighs' relative rate, is the two hips' powers summed: it is set beside
    two people's hips (2 x 1.5 W/kg). Each settled peak says how long after its start it is; S1's sound ankle
    dorsiflexor moment is the steady gait's (well past the start), H3's the transient's tail (at the start)."""
    hip = _load(s1, "hip_power", "hip")
    assert hip.people == 3.0 and hip.words == "|power| (both hips)"
    steady, tail = _load(s1, "dorsiflexor_moment", "ankle"), _load(h3, "dorsiflexor_moment", "ankle")
    assert steady.settled_after_s is not None and tail.settled_after_s is not None
    assert tail.settled_after_s < 0.01 < steady.settled_after_s
    assert "sound ankle dorsiflexor moment 6.73 N m/kg (34x people's 0.2, settled 2.89)" in s1.record.explanation


def test_a_prosthetic_gaits_step_asymmetry_is_set_beside_able_bodied_symmetry(h3):
    """The passive roll-over walker stands on its prosthesis 1.358 s and on its sound leg 0.620 s: |SI| 74.7 %,
    beyond people's 10 % (able-bodied symmetry); a healthy walker's one step has no asymmetry row."""
    run = simulate_design(resolve_design(ROOT / "designs" / "examples" / "rollover_under_ankle_S1.yaml"))
    load = _load(run, "step_duration_asymmetry", "walker")
    assert load.model == pytest.approx(abs(run.record.metrics.symmetry.heel_strike_step_duration_pct))
    assert load.model > 70 and load.beyond and load.units == "%"
    assert not [x for x in h3.record.people if x.quantity == "step_duration_asymmetry"]
