# Subject S3 of Sinnet, Zhao and Ames, "Simulating Prosthetic Devices with Human-Inspired Hybrid Control".
# Anthropometrics from the paper's Fig. 2b, human functions from its Table I, as transcribed in prosim's spec
# (sections 2 and 7.1) and mapped onto named forms per row as docs/model.md section 7.2 says.
# Units: SI. Fig. 2b gives lengths in cm: thigh 39.2 cm -> 0.392 m, calf 37.6 cm -> 0.376 m.
# Masses sum to m_h + 2 m_t + 2 m_c = 47.7 kg.
id: S3
description: "Subject S3 of the reference paper (female, 19), Fig. 2b and Table I"
source: "R. W. Sinnet, H. Zhao, A. D. Ames, Simulating Prosthetic Devices with Human-Inspired Hybrid Control, Texas A&M University: Fig. 2b (anthropometrics), Table I (human functions), transcribed in prosim's docs/model.md section 2 and 7"
sex: F
age: 19
height: 1.635          # m (Fig. 2b: 163.5 cm)
weight_printed: 53.6    # kg, as printed; not used by the model
notes:
  - "Weight discrepancy in the paper's Fig. 2b: S3's masses and lengths repeat S2's exactly (they sum to 47.7 kg), not S3's printed weight of 53.6 kg. The printed columns look shifted (S4's masses sum to 53.7 kg, about S3's printed 53.6 kg). The model uses the masses and lengths as printed, since only they enter it."
  - "Point masses at the segment midpoints and no segment inertia: the paper's five-point-mass model (positions decided, docs/model.md sections 4 and 11.5)."
segments:
  hip_mass: 32.3        # kg, m_h
  thigh:                  # each leg: m_t, L_t
    mass: 4.8             # kg
    length: 0.392         # m
    com: 0.5              # fraction of the length from the hip
    inertia: 0.0          # kg m^2 about the centre of mass
  shank:                  # each leg, calf and foot: m_c, L_c
    mass: 2.9             # kg
    length: 0.376         # m
    com: 0.5              # fraction of the length from the knee
    inertia: 0.0          # kg m^2 about the centre of mass
human_functions:          # functions of the phase variable tau (s)
  hip_position:           # p_hip (m) = c0 + c1 t; c1 = a6 is v_hip (m/s), c0 = a7
    form: linear
    coefficients: {c0: 0.739, c1: 1.532}
    cor: 0.999
    table_row: {a1: 0, a2: 0, a3: 0, a4: 0, a5: 0, a6: 1.532, a7: 0.739}
    note: "Table I row p_hip: c1 = a6 (v_hip), c0 = a7. c0 is in the paper's motion-capture frame and never enters the controller (docs/model.md section 7.2)."
  swing_slope:            # m_nsl (dimensionless dx/dz of the hip-to-swing-foot line) = A sin(w t + phi) + c
    form: sinusoid
    coefficients: {A: -0.424, w: 8.470, phi: -2.100, c: -0.112}
    cor: 0.999
    table_row: {a1: 0, a2: 8.470, a3: -2.100, a4: -0.424, a5: 0, a6: 0, a7: -0.112}
    note: "Table I row m_nsl, read per row (docs/model.md section 7.2, 11.2): A = a4, w = a2, phi = a3, c = a7."
  stance_knee:            # th_stk (rad) = A sin(w t + phi) + c with phi = a3 + pi/2: a cosine
    form: sinusoid
    coefficients: {A: 0.045, w: 16.738, phi: 1.5707963267948966, c: -0.378}
    cor: 0.986
    table_row: {a1: 0.045, a2: 16.738, a3: 0, a4: 0.894, a5: 2.255, a6: 0, a7: -0.378}
    note: "Table I row th_stk (row label decided, docs/model.md section 11.3), read per row (docs/model.md section 7.2): A = a1, w = a2, phi = a3 + pi/2 (a3 = 0), c = a7. Table I's a4 = 0.894 and a5 = 2.255 are unused by the per-row reading (docs/model.md section 11.2)."
  swing_knee:             # th_nsk (rad) = A exp(-((t - mu)/sigma)^2) + c
    form: gaussian
    coefficients: {A: -0.965, mu: 0.179, sigma: 0.119, c: -0.274}
    cor: 0.993
    table_row: {a1: -0.965, a2: 0.179, a3: 0.119, a4: -0.274}
    note: "Table I row th_nsk (four parameters): A = a1, mu = a2, sigma = a3, c = a4 (docs/model.md section 7.2)."
