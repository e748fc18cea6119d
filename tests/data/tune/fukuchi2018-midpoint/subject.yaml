# Subject fukuchi2018-midpoint, fitted by `prosim fit` (prosim 0.1.0) from sagittal.csv
# on 2026-12-17T14:26:09Z. SI units and radians. The human functions are functions of the phase variable tau (s).
# fit.json beside this file has every candidate form, the steps and the curves; fit.png shows them (the paper's Fig. 3).
id: fukuchi2018-midpoint
description: Fitted by prosim fit from sagittal.csv (3 steps)
source: Fukuchi CA, Fukuchi RK, Duarte M (2018) PeerJ 6:e4640, doi:10.7717/peerj.4640; data doi:10.6084/m9.figshare.5722711
  (CC BY 4.0), one overground trial as bundled by gaitkit 1.5.0 (MIT); subjects/fukuchi2018/sagittal.csv fitted
  with --hip-point midpoint
sex: null
age: null
height: null
weight_printed: null
notes:
- 'Provenance: prosim 0.1.0 `prosim fit` on 2026-12-17T14:26:09Z; source file sagittal.csv (csv, 55713 bytes, sha256
  74ffac6cef3dd05bb19130fb6f01182b524b782da68903eea913d284f70bb84a, at ../../../../subjects/fukuchi2018/sagittal.csv
  from the subject''s folder); options {"anthropometrics": "winter", "cutoff_hz": 6.0, "events": "auto", "hip_centre":
  "harrington", "hip_point": "midpoint", "mass": 70.0, "max_gap": 0.1, "side": "both"}.'
- 'Fit quality: hip_position linear COR 0.9996 NRMSE 0.009 (steps'' CMC 1.000), swing_slope sinusoid COR 0.9997
  NRMSE 0.008 (steps'' CMC 1.000), stance_knee fourier3 COR 0.9985 NRMSE 0.014 (steps'' CMC 0.959), swing_knee fourier3
  COR 0.9999 NRMSE 0.003 (steps'' CMC 0.998); every candidate form, the steps and the curves are in fit.json beside
  this file.'
- 'Steps: 3 steps averaged (2 standing on the right leg, 1 on the left), from 1 full stride of the left leg and
  1 of the right; mean step 0.542 s. The paper averaged about three steps in each of eight trials per subject; with
  so few steps the average, and so the fit, rests on these alone.'
- 'Segment lengths measured from the markers in the sagittal plane, averaged over frames and legs: thigh (hip to
  knee) 0.3898 m (L 0.3871, R 0.3926, sd 0.0062), shank (knee to ankle) 0.4167 m (L 0.4146, R 0.4187, sd 0.0065).'
- 'Segment masses: body mass 70 kg from --mass, distributed by Winter, Biomechanics and Motor Control of Human Movement,
  4th ed. (2009), Table 4.1: thigh 10.00 %, shank and foot 6.10 % of body mass per leg, the rest at the hip. Centres
  of mass and inertias from the same table (thigh: centre 0.433 of the length from the hip, radius of gyration 0.323;
  shank: the table''s leg, 0.433 and 0.302, plus the foot''s mass as a point at the ankle), not the paper''s midpoint
  point masses (docs/model.md sections 4 and 11.5).'
- 'Conventions (docs/model.md sections 3, 7): the model''s foot is a point at the ankle, so the ankle landmark is
  the foot; each function is measured on the chain of the leg it describes, from that leg''s own hip landmark (hip
  position and stance knee: the stance leg; slope and swing knee: the swing leg). tau = 0 at the heel strike that
  starts a step.'
- 'Data: axes: forward = +x, vertical = +y'
- 'Data: low-pass: Butterworth, 2nd order forward and backward (zero lag), 6 Hz: designed at 7.479 Hz (/ 0.802,
  Winter''s two-pass correction), -3 dB of the two passes at 6.017 Hz'
- 'Data: events: zeni (the file records no events; events from the markers (Zeni et al. 2008))'
segments:
  hip_mass: 47.46
  thigh:
    mass: 7.0
    length: 0.3898
    com: 0.433
    inertia: 0.11097
  shank:
    mass: 4.27
    length: 0.4167
    com: 0.5678
    inertia: 0.09474
human_functions:
  hip_position:
    form: linear
    coefficients:
      c0: -0.335114
      c1: 1.150442
    cor: 0.9996
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form linear (c0 + c1 t), COR 0.9996, rms residual 0.00526 m, NRMSE 0.009; CMC between the steps 1.000;
      the only form tried. Section 3''s frame: the hip''s forward position relative to the stance ankle, so c0 differs
      from Table I''s offset (docs/model.md section 7.2); c1 is v_hip.'
  swing_slope:
    form: sinusoid
    coefficients:
      A: 0.508465
      w: 6.919184
      phi: 0.629399
      c: 0.053738
    cor: 0.9997
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form sinusoid (A sin(w t + phi) + c), COR 0.9997, rms residual 0.00778, NRMSE 0.008; CMC between the steps
      1.000; chosen by COR - 0.001 x coefficients over: gaussian 0.9996 (rejected: leaves the data''s range by 0.208
      (more than 0.0975) over [T, 1.3 T]), cwf 0.9998, fourier2 0.9998, fourier3 1.0000.'
  stance_knee:
    form: fourier3
    coefficients:
      a0: -0.180885
      a1: 0.052133
      b1: -0.079998
      a2: 0.089356
      b2: -0.024262
      a3: 0.032832
      b3: -0.006697
      w: 8.269784
    cor: 0.9985
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form fourier3 (a0 + sum over k = 1..3 of (a_k cos(k w t) + b_k sin(k w t))), COR 0.9985, rms residual 0.00459
      rad, NRMSE 0.014; CMC between the steps 0.959; chosen by COR - 0.001 x coefficients over: sinusoid 0.8788,
      gaussian 0.8724, cwf 0.9898, fourier2 0.9877 (rejected: leaves the data''s range by 0.147 (more than 0.1)
      over [T, 1.3 T]).'
  swing_knee:
    form: fourier3
    coefficients:
      a0: -0.558502
      a1: 0.478973
      b1: -0.352331
      a2: -0.066388
      b2: 0.022617
      a3: -0.027181
      b3: 0.039753
      w: 9.383183
    cor: 0.9999
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form fourier3 (a0 + sum over k = 1..3 of (a_k cos(k w t) + b_k sin(k w t))), COR 0.9999, rms residual 0.00402
      rad, NRMSE 0.003; CMC between the steps 0.998; chosen by COR - 0.001 x coefficients over: sinusoid 0.9931,
      gaussian 0.9927 (rejected: leaves the data''s range by 0.229 (more than 0.1) over [T, 1.3 T]), cwf 0.9987
      (rejected: leaves the data''s range by 0.105 (more than 0.1) over [T, 1.3 T]), fourier2 0.9990 (rejected:
      b1 at its bound).'
