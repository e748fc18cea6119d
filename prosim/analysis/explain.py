"""The verdict in words a designer understands, with the physical reason where prosim knows it."""

from __future__ import annotations

from prosim.analysis.orbit import PeriodicOrbit
from prosim.control.law import ALPHA, HU_LITERAL, PR
from prosim.model._generated import hip_x, hip_x_jacobian
from prosim.simulate.system import HybridSystem


def explain(system: HybridSystem, orbit: PeriodicOrbit) -> str:
    """The verdict in words a designer understands, with the physical reason where prosim knows it."""
    fall = orbit.fall
    if orbit.verdict != "falls" or fall is None:
        return orbit.explanation
    text = f"The walker falls in {fall.domain} at t = {fall.time:.3f} s: {fall.explanation}."
    domain = next(d for d in system.domains if d.name == fall.domain)
    if fall.reason == "fell_back" and domain.mode == PR and domain.ctrl[ALPHA] == 0.0:
        assert orbit.trajectory is not None  # a fall keeps the run up to it
        seg = orbit.trajectory.segments[-1]
        x0 = seg.x[0]
        speed = float(hip_x_jacobian(x0[:4], domain.p) @ x0[4:])
        behind = -float(hip_x(fall.state[:4], domain.p))
        text += (
            " Standing on the prosthesis with a passive ankle, no joint torque can change the body's angular"
            " momentum about the prosthetic foot: only gravity acts on it, so the hip must vault over the foot"
            f" on the momentum the human step left. This one left the hip moving forward at {speed:.2f} m/s"
            f" after the impact, and it stopped {behind * 100:.1f} cm short of passing over the foot. The paper"
            " as printed (hip_velocity_scale 1.0) falls back like this for all four subjects. What walks: a"
            " stronger push-off from the sound side (controller.hip_velocity_scale about 2 to 2.5; prosim's"
            " paper designs use 2.5) or a powered ankle (prosthesis.ankle: {mode: powered, alpha: 0.1} or more)."
        )
    elif fall.reason == "diverged" and domain.mode == HU_LITERAL:
        text += (
            " This is the paper's wording of the HU controller (construction literal): holding the swing slope"
            " with the hip gives the prosthetic knee a negative effective inertia, so any positive PD gain runs"
            " away within milliseconds. Use construction: override (the default)."
        )
    return text
