# Subject S1 of Sinnet, Zhao and Ames, "Simulating Prosthetic Devices with Human-Inspired Hybrid Control".
# Anthropometrics from the paper's Fig. 2b, human functions from its Table I, as transcribed in prosim's spec
# (sections 2 and 7.1) and mapped onto named forms per row as docs/model.md section 7.2 says.
# Units: SI. Fig. 2b gives lengths in cm: thigh 40.1 cm -> 0.401 m, calf 43.6 cm -> 0.436 m.
# Masses sum to m_h + 2 m_t + 2 m_c = 90.7 kg.
id: S1
description: "Subject S1 of the reference paper (male, 22), Fig. 2b and Table I"
source: "R. W. Sinnet, H. Zhao, A. D. Ames, Simulating Prosthetic Devices with Human-Inspired Hybrid Control, Texas A&M University: Fig. 2b (anthropometrics), Table I (human functions), transcribed in prosim's docs/model.md section 2 and 7"
sex: M
age: 22
height: 1.695          # m (Fig. 2b: 169.5 cm)
weight_printed: 90.7    # kg, as printed; not used by the model
notes:
  - "The masses of Fig. 2b sum to 90.7 kg, the printed weight."
  - "Point masses at the segment midpoints and no segment inertia: the paper's five-point-mass model (positions decided, docs/model.md sections 4 and 11.5)."
segments:
  hip_mass: 61.5        # kg, m_h
  thigh:                  # each leg: m_t, L_t
    mass: 9.1             # kg
    length: 0.401         # m
    com: 0.5              # fraction of the length from the hip
    inertia: 0.0          # kg m^2 about the centre of mass
  shank:                  # each leg, calf and foot: m_c, L_c
    mass: 5.5             # kg
    length: 0.436         # m
    com: 0.5              # fraction of the length from the knee
    inertia: 0.0          # kg m^2 about the centre of mass
human_functions:          # functions of the phase variable tau (s)
  hip_position:           # p_hip (m) = c0 + c1 t; c1 = a6 is v_hip (m/s), c0 = a7
    form: linear
    coefficients: {c0: 0.705, c1: 1.177}
    cor: 0.999
    table_row: {a1: 0, a2: 0, a3: 0, a4: 0, a5: 0, a6: 1.177, a7: 0.705}
    note: "Table I row p_hip: c1 = a6 (v_hip), c0 = a7. c0 is in the paper's motion-capture frame and never enters the controller (docs/model.md section 7.2)."
  swing_slope:            # m_nsl (dimensionless dx/dz of the hip-to-swing-foot line) = A sin(w t + phi) + c
    form: sinusoid
    coefficients: {A: -0.405, w: 7.461, phi: -2.453, c: -0.119}
    cor: 0.999
    table_row: {a1: 0, a2: 7.461, a3: -2.453, a4: -0.405, a5: 0, a6: 0, a7: -0.119}
    note: "Table I row m_nsl, read per row (docs/model.md section 7.2, 11.2): A = a4, w = a2, phi = a3, c = a7."
  stance_knee:            # th_stk (rad) = A sin(w t + phi) + c with phi = a3 + pi/2: a cosine
    form: sinusoid
    coefficients: {A: 0.083, w: 13.326, phi: 1.5707963267948966, c: -0.257}
    cor: 0.993
    table_row: {a1: 0.083, a2: 13.326, a3: 0, a4: 2.503, a5: 4.155, a6: 0, a7: -0.257}
    note: "Table I row th_stk (row label decided, docs/model.md section 11.3), read per row (docs/model.md section 7.2): A = a1, w = a2, phi = a3 + pi/2 (a3 = 0), c = a7. Table I's a4 = 2.503 and a5 = 4.155 are unused by the per-row reading (docs/model.md section 11.2)."
  swing_knee:             # th_nsk (rad) = A exp(-((t - mu)/sigma)^2) + c
    form: gaussian
    coefficients: {A: -1.015, mu: 0.243, sigma: 0.119, c: -0.149}
    cor: 0.993
    table_row: {a1: -1.015, a2: 0.243, a3: 0.119, a4: -0.149}
    note: "Table I row th_nsk (four parameters): A = a1, mu = a2, sigma = a3, c = a4 (docs/model.md section 7.2)."
