/* The hybrid edge and the contact in C: roll-over feet, the fall monitors, the guard, the plastic impact with
 * the relabeling and the ground's force.
 *
 * A statement-by-statement port of prosim/model/feet.py, prosim/simulate/events.py, prosim/model/impact.py
 * (impact_velocity, relabel) and prosim/model/ground.py (contact_into); each function names the Python function
 * it ports, whose docstring is the documentation. Included by engine.c after closed_loop.c.
 */

/* ---------------------------------------------------------------- prosim/model/feet.py */

static double walker_mass(const double *p)
{
    return p[P_HIP_MASS] + p[P_STANCE_CALF + LINK_MASS] + p[P_STANCE_THIGH + LINK_MASS]
           + p[P_SWING_THIGH + LINK_MASS] + p[P_SWING_CALF + LINK_MASS];
}

#ifdef PROSIM_POINT_FEET_ONLY
/* benchmarks/point_feet.py builds the engine with this defined: the roll-over feet's code compiled out, to measure
 * what it costs point-foot designs (their results are the same: every arc branch tests these first) */
static int stance_arc(const double *p) { return (void)p, 0; }

static int swing_arc(const double *p) { return (void)p, 0; }

static int has_arc(const double *p) { return (void)p, 0; }
#else
static int stance_arc(const double *p) { return p[P_STANCE_FOOT + FOOT_ON] != 0.0; }

static int swing_arc(const double *p) { return p[P_SWING_FOOT + FOOT_ON] != 0.0; }

static int has_arc(const double *p) { return p[P_STANCE_FOOT + FOOT_ON] != 0.0 || p[P_SWING_FOOT + FOOT_ON] != 0.0; }
#endif

static double swing_shank_angle(const double *q)
{
    const double a = q[0] + q[1] + q[2] + M_PI - q[3];
    return atan2(sin(a), cos(a));
}

static double swing_contact_angle(const double *q, const double *p)
{
    if (!swing_arc(p))
        return 0.0;
    const double a = swing_shank_angle(q);
    const double lo = PY_MAX(a, p[P_SWING_FOOT + FOOT_HEEL]);
    return PY_MIN(lo, p[P_SWING_FOOT + FOOT_TOE]);
}

static double guard_height(const double *q, const double *p)
{
    if (!has_arc(p))
        return swing_foot_height(q, p);
    return stance_ankle_z(q, p) + swing_arc_height(q, p, swing_contact_angle(q, p));
}

static double rolling_margin(const double *q, const double *p)
{
    if (!stance_arc(p))
        return 1.0;
    return PY_MIN(q[0] - p[P_STANCE_FOOT + FOOT_HEEL], p[P_STANCE_FOOT + FOOT_TOE] - q[0]);
}

/* add_arc_terms: a rolling stance foot's terms of M and bias added to T; scratch (4, 4) overwritten */
static void add_arc_terms(const double *q, const double *dq, const double *p, double *T, double scratch[4][4])
{
    if (!stance_arc(p))
        return;
    double *J = &scratch[0][0]; /* (2, 4) */
    double *c = &scratch[2][0];
    double *dA = &scratch[3][0];
    com_jacobian_into(q, p, J);
    com_curvature_into(q, dq, p, c);
    stance_ankle_derivatives_into(q, p, dA);
    const double m = walker_mass(p);
    const double ax = dA[0], az = dA[1], bx = dA[2], bz = dA[3];
    const double w0 = dq[0] * dq[0];
    for (int j = 0; j < 4; j++) {
        const double w = m * (J[j] * ax + J[4 + j] * az);
        T[T_M + j] += w;
        T[T_M + 4 * j] += w;
        T[T_BIAS + j] += m * w0 * (J[j] * bx + J[4 + j] * bz);
    }
    T[T_M] += m * (ax * ax + az * az);
    T[T_BIAS] += m * (ax * c[0] + az * c[1] + (ax * bx + az * bz) * w0 + p[P_GRAVITY] * az);
}

/* ---------------------------------------------------------------- prosim/simulate/events.py */

static double collapse_height(const double *p)
{
    return HIP_TOO_LOW_FRACTION * (p[P_STANCE_CALF + LINK_LENGTH] + p[P_STANCE_THIGH + LINK_LENGTH]);
}

/* monitor: the k-th signed monitor at x (8,) */
static double monitor(int k, const double *x, const double *p, double collapse, double drop)
{
    if (k == STRIKE) {
        if (has_arc(p))
            return guard_height(x, p) + drop;
        return swing_foot_height(x, p) + drop;
    }
    if (k == FELL_BACK)
        return hip_x_rate(x, x + 4, p);
    if (k == HIP_TOO_LOW) {
        if (stance_arc(p))
            return hip_z(x, p) + stance_ankle_z(x, p) - collapse;
        return hip_z(x, p) - collapse;
    }
    if (k == DIVERGED) {
        double fastest = 0.0;
        for (int j = 4; j < 8; j++)
            fastest = PY_MAX(fastest, fabs(x[j]));
        return MAX_JOINT_SPEED - fastest;
    }
    if (stance_arc(p))
        return rolling_margin(x, p);
    return 1.0;
}

static int strike_armed(const double *x, const double *p) { return swing_foot_x(x, p) > FOOT_AHEAD; }

/* ---------------------------------------------------------------- prosim/model/impact.py */

/* impact_velocity: the extended post-impact velocities (6,) into dqe_plus */
static void impact_velocity(const double *q, const double *dq_minus, const double *p, double *dqe_plus)
{
    double Me[36], J[12], X[12], L[48];
    double dqe_minus[6] = {0.0, 0.0, dq_minus[0], dq_minus[1], dq_minus[2], dq_minus[3]};
    extended_mass_matrix_into(q, p, Me);
    if (has_arc(p)) {
        swing_arc_jacobian_ext_into(q, p, swing_contact_angle(q, p), J);
        if (stance_arc(p)) {
            double dA[4];
            stance_ankle_derivatives_into(q, p, dA);
            dqe_minus[0] = dA[0] * dq_minus[0];
            dqe_minus[1] = dA[1] * dq_minus[0];
        }
    } else {
        swing_foot_jacobian_ext_into(q, p, J);
    }
    ldl_solve(Me, J, X, 2, L, 6);
    double G[4], b[2], impulse[2], w[6];
    for (int r = 0; r < 2; r++) {
        double acc = 0.0;
        for (int i = 0; i < 6; i++)
            acc += J[6 * r + i] * dqe_minus[i];
        b[r] = acc;
        for (int c = 0; c < 2; c++) {
            double g = 0.0;
            for (int i = 0; i < 6; i++)
                g += J[6 * r + i] * X[6 * c + i];
            G[2 * r + c] = g;
        }
    }
    solve_into(G, 2, b, impulse, w, 3, 2);
    for (int i = 0; i < 6; i++)
        dqe_plus[i] = dqe_minus[i] - (X[i] * impulse[0] + X[6 + i] * impulse[1]);
}

/* R x for the relabeling matrix R (4, 4), summed as (R0 x0 + R2 x2) + (R1 x1 + R3 x3): the order of the BLAS
 * kernel (OpenBLAS's dgemv on x86-64) that 0.1's numba engine used for this product, so that the shipped
 * results carried over bit for bit; fixed here, it no longer depends on the machine's BLAS. */
static double relabel_row(int i, const double *x)
{
    return (RELABEL[i][0] * x[0] + RELABEL[i][2] * x[2]) + (RELABEL[i][1] * x[1] + RELABEL[i][3] * x[3]);
}

/* reset_into (events.py) = impact_map (impact.py): the plastic impact then the relabeling R q + c, R dq */
static void reset_into(const double *x_minus, const double *p, double *x_plus)
{
    double dqe[6];
    impact_velocity(x_minus, x_minus + 4, p, dqe);
    for (int i = 0; i < 4; i++) {
        x_plus[i] = relabel_row(i, x_minus) + RELABEL_OFFSET[i];
        x_plus[4 + i] = relabel_row(i, dqe + 2);
    }
}

/* ---------------------------------------------------------------- prosim/model/ground.py */

/* contact_into: the stance foot's ground force, the swing foot's height and speed, the contact point */
static void contact_into(const double *q, const double *dq, const double *ddq, const double *p, double *out)
{
    double J[8], c[2], Jh[4], dA[4];
    com_jacobian_into(q, p, J);
    com_curvature_into(q, dq, p, c);
    const double m = walker_mass(p);
    double ax = c[0], az = c[1];
    for (int j = 0; j < 4; j++) {
        ax += J[j] * ddq[j];
        az += J[4 + j] * ddq[j];
    }
    out[CONTACT_X] = 0.0;
    if (stance_arc(p)) {
        stance_ankle_derivatives_into(q, p, dA);
        ax += dA[0] * ddq[0] + dA[2] * dq[0] * dq[0];
        az += dA[1] * ddq[0] + dA[3] * dq[0] * dq[0];
        out[CONTACT_X] = p[P_STANCE_FOOT + FOOT_UP] * sin(q[0]) + p[P_STANCE_FOOT + FOOT_FORWARD] * cos(q[0]);
    }
    out[FX] = m * ax;
    out[FZ] = m * (az + p[P_GRAVITY]);
    if (has_arc(p)) {
        out[SWING_HEIGHT] = guard_height(q, p);
        swing_arc_height_jacobian_into(q, p, swing_contact_angle(q, p), Jh);
    } else {
        out[SWING_HEIGHT] = swing_foot_height(q, p);
        swing_foot_height_jacobian_into(q, p, Jh);
    }
    double v = 0.0;
    for (int j = 0; j < 4; j++)
        v += Jh[j] * dq[j];
    if (stance_arc(p)) {
        stance_ankle_derivatives_into(q, p, dA);
        v += dA[1] * dq[0];
    }
    out[SWING_SPEED] = v;
}
