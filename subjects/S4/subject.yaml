# Subject S4 of Sinnet, Zhao and Ames, "Simulating Prosthetic Devices with Human-Inspired Hybrid Control".
# Anthropometrics from the paper's Fig. 2b, human functions from its Table I, as transcribed in prosim's spec
# (sections 2 and 7.1) and mapped onto named forms per row as docs/model.md section 7.2 says.
# Units: SI. Fig. 2b gives lengths in cm: thigh 40.3 cm -> 0.403 m, calf 38.1 cm -> 0.381 m.
# Masses sum to m_h + 2 m_t + 2 m_c = 53.7 kg.
id: S4
description: "Subject S4 of the reference paper (male, 30), Fig. 2b and Table I"
source: "R. W. Sinnet, H. Zhao, A. D. Ames, Simulating Prosthetic Devices with Human-Inspired Hybrid Control, Texas A&M University: Fig. 2b (anthropometrics), Table I (human functions), transcribed in prosim's docs/model.md section 2 and 7"
sex: M
age: 30
height: 1.700          # m (Fig. 2b: 170.0 cm)
weight_printed: 69.1    # kg, as printed; not used by the model
notes:
  - "Weight discrepancy in the paper's Fig. 2b: S4's masses sum to 53.7 kg, which is S3's printed weight (53.6 kg), not S4's own 69.1 kg. The printed columns look shifted, so H4 and P4 probably use a 53.6 kg person's masses for a 69.1 kg subject. The model uses the masses and lengths as printed, since only they enter it."
  - "Point masses at the segment midpoints and no segment inertia: the paper's five-point-mass model (positions decided, docs/model.md sections 4 and 11.5)."
segments:
  hip_mass: 36.3        # kg, m_h
  thigh:                  # each leg: m_t, L_t
    mass: 5.4             # kg
    length: 0.403         # m
    com: 0.5              # fraction of the length from the hip
    inertia: 0.0          # kg m^2 about the centre of mass
  shank:                  # each leg, calf and foot: m_c, L_c
    mass: 3.3             # kg
    length: 0.381         # m
    com: 0.5              # fraction of the length from the knee
    inertia: 0.0          # kg m^2 about the centre of mass
human_functions:          # functions of the phase variable tau (s)
  hip_position:           # p_hip (m) = c0 + c1 t; c1 = a6 is v_hip (m/s), c0 = a7
    form: linear
    coefficients: {c0: 0.538, c1: 0.946}
    cor: 0.999
    table_row: {a1: 0, a2: 0, a3: 0, a4: 0, a5: 0, a6: 0.946, a7: 0.538}
    note: "Table I row p_hip: c1 = a6 (v_hip), c0 = a7. c0 is in the paper's motion-capture frame and never enters the controller (docs/model.md section 7.2)."
  swing_slope:            # m_nsl (dimensionless dx/dz of the hip-to-swing-foot line) = A sin(w t + phi) + c
    form: sinusoid
    coefficients: {A: -0.404, w: 7.047, phi: -2.476, c: -0.157}
    cor: 0.999
    table_row: {a1: 0, a2: 7.047, a3: -2.476, a4: -0.404, a5: 0, a6: 0, a7: -0.157}
    note: "Table I row m_nsl, read per row (docs/model.md section 7.2, 11.2): A = a4, w = a2, phi = a3, c = a7."
  stance_knee:            # th_stk (rad) = A sin(w t + phi) + c with phi = a3 + pi/2: a cosine
    form: sinusoid
    coefficients: {A: 0.080, w: 13.379, phi: 1.5707963267948966, c: -0.219}
    cor: 0.981
    table_row: {a1: 0.080, a2: 13.379, a3: 0, a4: 1.081, a5: 1.662, a6: 0, a7: -0.219}
    note: "Table I row th_stk (row label decided, docs/model.md section 11.3), read per row (docs/model.md section 7.2): A = a1, w = a2, phi = a3 + pi/2 (a3 = 0), c = a7. Table I's a4 = 1.081 and a5 = 1.662 are unused by the per-row reading (docs/model.md section 11.2)."
  swing_knee:             # th_nsk (rad) = A exp(-((t - mu)/sigma)^2) + c
    form: gaussian
    coefficients: {A: -1.062, mu: 0.259, sigma: 0.131, c: -0.116}
    cor: 0.995
    table_row: {a1: -1.062, a2: 0.259, a3: 0.131, a4: -0.116}
    note: "Table I row th_nsk (four parameters): A = a1, mu = a2, sigma = a3, c = a4 (docs/model.md section 7.2)."
