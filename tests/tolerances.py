"""Every numerical tolerance of the test suite, in one table (style.md rule 6)."""

ALGEBRA = 1e-12
"""Identities evaluated in floating point (symmetry, involutions, conservation through an impact)."""
FD_FIRST = 1e-6
"""Central differences (step 1e-5) against analytic first derivatives: truncation ~1e-10, rounding ~1e-11."""
FD_SECOND = 1e-5
"""Second derivatives by central differences (step 1e-4): truncation ~1e-8 times the third derivative."""
ENERGY_DRIFT = 1e-8
"""Relative drift of the total energy over one second of unforced motion at rtol 1e-12 (DOP853)."""
SPEC_FIXED_POINT = 1e-4
"""Fixed points against the 6-digit references of docs/model.md section 10.2."""
SPEC_EIGENVALUE = 1e-3
"""The dominant eigenvalue's modulus against the 4-digit references of docs/model.md section 10.2 (1e-3 is the
issue's bound)."""
SPEC_STEP = 1e-4
"""Step durations and lengths against the 4-digit references of docs/model.md section 10.2 (s, m)."""
EPS_SENSITIVITY = 1e-3
"""How far the fixed point may move for eps in [0.01, 0.05] (docs/model.md section 10.2)."""
GUARD_AT_FIG5A = 3.2e-3
"""|h| at the paper's Fig. 5a configurations, m: the table's 3-decimal rounding (docs/model.md section 11.1 says 3.1 mm;
P1 gives 3.105 mm)."""
ENGINE_STATE = 1e-9
"""Post-impact states between the compiled engine and the reference path (same method and tolerance)."""
ENGINE_TIME = 1e-10
"""Event times between the two engines (s)."""
ENGINE_EIGENVALUE = 1e-6
"""Dominant eigenvalue between the two engines' Poincare Jacobians (central differences, step 1e-6)."""
WORK_BALANCE = 2e-3
"""Net joint work over a period against the kinetic energy the impacts remove: the metrics' quadrature
(Hermite-interpolated sub-steps, trapezoid) is accurate to about 1e-3 on H1 and 1e-4 on P1."""
ENGINE_CLOSED_LOOP = 1e-10
"""Torques and accelerations along a step between the engines' closed loops (relative; 1e-8 absolute in N m
and rad/s^2): the same control law, compiled or with numpy and LAPACK solves."""
WORK_QUADRATURE = 3e-2
"""Work and peak knee flexion from the metrics' Hermite sub-steps against the trapezoid on the integrator's
steps (relative): on P1 the negative prosthetic-knee work differs by 1.8 %, the total absolute work by 0.1 %."""
CONTACT_FORCE_FD = 1e-5
"""m (a_com + g) with a_com the second central difference (Richardson, step 2e-5 s) of the centre of mass along a
DOP853 rtol 1e-12 integration, against the ground force from the closed loop's accelerations at its states,
relative to |F| + m g: measured 7.7e-7 (P1, HU); the margin is for the difference's rounding."""
CONTACT_FORCE_DENSE = 1e-3
"""The ground force on the dense grid (the engine's steps at rtol 1e-8, cubic Hermite sub-steps) against the
force at the states of a DOP853 rtol 1e-12 integration, relative to |F| + m g: measured 3.1e-4 (H1, 3 ms after
the impact). The engine's states are exact to 1e-9 at its steps; between them the cubic interpolant's velocities
are off by up to 1.2e-3 rad/s in H1's first, 5.7 ms long, step, and the torques of the feedback-linearizing
transient amplify that."""
MOMENTUM_BALANCE = 1e-4
"""Over one period, (integral of F dt + the strikes' impulses) against (0, m g T), relative to m g T: the
trapezoid on the dense grid; measured 3.5e-5 (H1) and 7.9e-6 (P1), each step alone at most 3.5e-5."""
SECTION_EIGENVALUE = 1e-6
"""The dominant eigenvalue of a prosthetic orbit on the HU section against the PR section: the two two-step maps
are conjugate (B after A, A after B) and share their eigenvalues; both Jacobians by central differences (step
1e-6) with the compiled engine. P1: 1.1e-7."""
FAST_EIGENVALUES = 1e-5
"""Bound on the moduli of a healthy orbit's six non-dominant eigenvalues: truly ~exp(-T/eps) ~ 1e-13, seen
through the finite-difference noise (about 1e-7 at step 1e-6). H1: 1.9e-7."""
WORK_SUBSTEPS = 1e-4
"""Change of the metrics' work integrals between 8 and 16 Hermite sub-steps, relative to the period's total
absolute work. Not 1e-6: the trapezoid on the sub-steps converges as their width squared (measured: H1 6.2e-5,
P1 1.8e-5, both on the total absolute work; each doubling divides the change by 4, so 1e-6 would take about 256
sub-steps or a higher-order rule)."""
WORK_DENSE = 2e-4
"""The metrics' work integrals against the same integrals on the integrator's own dense output (scipy DOP853,
64 trapezoid points a step), relative to the period's total absolute work: the Hermite sub-steps' quadrature
error. Measured: P1 2.0e-5; H1 1.35e-4 (its total absolute work), hence 2e-4, not 1e-4."""
REPORTED_EIGENVALUE = 1e-7
"""The reported dominant eigenvalue (Arnoldi, central-difference products of step 1e-4) against a fresh full
central-difference Jacobian's at the run's own fixed point with the same engine, where the eigenvalue is
well-conditioned: measured 6e-10 (P1) to 1.2e-7 (S1, whose fresh Jacobian itself moves by 1.5e-7 when its step is
halved or doubled). For an ill-conditioned eigenvalue the fresh Jacobian's own spread over its step sets the bar
(tests/test_walking.py). Also the bar for moving the fixed point by 1e-11 (two search paths): at step 1e-4 the
dominant eigenvalue moved by 1.0e-9 on S1, 3.1e-10 on H1 (at step 1e-6 by 2.1e-6 on S1; python
tools/eigen_step.py)."""
ILL_CONDITIONED_EIGENVALUE = 5e-5
"""P2's dominant eigenvalue (modulus 0.0032) between fixed points 1e-12 apart (two engines, or two paths to the
orbit). Not 1e-7: its eigenvalue condition number is about 8.5e3, so the Jacobian's rounding noise (the maps agree
to 5e-13 between the engines, each entry to 3.4e-7 at step 1e-6) moves it by 0.6-1.4e-5 (measured on the compiled
engine, points moved by 1e-12; compiled against reference 5.8e-6)."""
