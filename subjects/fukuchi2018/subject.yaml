# Subject fukuchi2018, fitted by `prosim fit` (prosim 0.1.0) from ../shared/data/fukuchi2018_overground_gaitkit/sagittal.csv
# on 2026-12-12T16:29:20Z. SI units and radians. The human functions are functions of the phase variable tau (s).
# fit.json beside this file has every candidate form, the steps and the curves; fit.png shows them (the paper's Fig. 3).
id: fukuchi2018
description: Fitted by prosim fit from sagittal.csv (3 steps)
source: Fukuchi CA, Fukuchi RK, Duarte M (2018) PeerJ 6:e4640, doi:10.7717/peerj.4640; data doi:10.6084/m9.figshare.5722711
  (CC BY 4.0), one overground trial as bundled by gaitkit 1.5.0 (MIT), converted to the sagittal CSV beside this
  file
sex: null
age: null
height: null
weight_printed: null
notes:
- 'Provenance: prosim 0.1.0 `prosim fit` on 2026-12-12T16:29:20Z; source file ../shared/data/fukuchi2018_overground_gaitkit/sagittal.csv
  (csv, 55713 bytes, sha256 74ffac6cef3dd05bb19130fb6f01182b524b782da68903eea913d284f70bb84a); options {"cutoff_hz":
  6.0, "events": "auto", "hip_point": "leg", "mass": 70.0, "max_gap": 0.1}.'
- 'Fit quality: hip_position linear COR 0.9992, swing_slope sinusoid COR 0.9996, stance_knee fourier3 COR 0.9989,
  swing_knee cwf COR 0.9991; every candidate form, the steps and the curves are in fit.json beside this file.'
- 'Steps: 3 steps averaged (2 standing on the right leg, 1 on the left), from 1 full stride of the left leg and
  1 of the right; mean step 0.542 s. The paper averaged about three steps in each of eight trials per subject; with
  so few steps the average, and so the fit, rests on these alone.'
- 'Segment lengths measured from the markers in the sagittal plane, averaged over frames and legs: thigh (hip to
  knee) 0.3898 m (L 0.3870, R 0.3925, sd 0.0063), shank (knee to ankle) 0.4165 m (L 0.4145, R 0.4186, sd 0.0064).'
- 'Segment masses: body mass 70 kg from --mass, distributed by Winter''s fractions (thigh 10.0 %, shank and foot
  6.1 % of body mass per leg, the rest at the hip; Winter, Biomechanics and Motor Control of Human Movement, 4th
  ed. (2009), Table 4.1). Point masses at the segment midpoints and no segment inertia, like the paper''s subjects
  (docs/model.md sections 4 and 11.5).'
- 'Conventions (docs/model.md sections 3, 7): the model''s foot is a point at the ankle, so the ankle landmark is the foot;
  each function is measured on the chain of the leg it describes, from that leg''s own hip landmark (hip position
  and stance knee: the stance leg; slope and swing knee: the swing leg). tau = 0 at the heel strike that starts
  a step.'
- 'Data: axes: forward = +x, vertical = +y'
- 'Data: low-pass: Butterworth, 2nd order forward and backward (zero lag), 6 Hz'
- 'Data: events: zeni (the file records no events; events from the markers (Zeni et al. 2008))'
segments:
  hip_mass: 47.46
  thigh:
    mass: 7.0
    length: 0.3898
    com: 0.5
    inertia: 0.0
  shank:
    mass: 4.27
    length: 0.4165
    com: 0.5
    inertia: 0.0
human_functions:
  hip_position:
    form: linear
    coefficients:
      c0: -0.296642
      c1: 1.016223
    cor: 0.9992
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form linear (c0 + c1 t), COR 0.9992, rms residual 0.00653 m; the only form tried. Section 3''s frame: the
      hip''s forward position relative to the stance ankle, so c0 differs from Table I''s offset (docs/model.md section 7.2); c1
      is v_hip.'
  swing_slope:
    form: sinusoid
    coefficients:
      A: 0.473379
      w: 6.966582
      phi: 0.577465
      c: 0.054407
    cor: 0.9996
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form sinusoid (A sin(w t + phi) + c), COR 0.9996, rms residual 0.00844; chosen by COR - 0.001 x coefficients
      over: gaussian 0.9995, cwf 0.9997, fourier2 0.9997, fourier3 1.0000.'
  stance_knee:
    form: fourier3
    coefficients:
      a0: -0.184621
      a1: 0.048053
      b1: -0.075955
      a2: 0.086385
      b2: -0.014528
      a3: 0.031969
      b3: -0.001976
      w: 8.378051
    cor: 0.9989
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form fourier3 (a0 + sum over k = 1..3 of (a_k cos(k w t) + b_k sin(k w t))), COR 0.9989, rms residual 0.00386
      rad; chosen by COR - 0.001 x coefficients over: sinusoid 0.8883, gaussian 0.8808, cwf 0.9894, fourier2 0.9878.'
  swing_knee:
    form: cwf
    coefficients:
      A: 0.453685
      B: -0.142646
      w: 10.421965
      z: -0.662383
      c: -0.616578
    cor: 0.9991
    table_row: null
    note: 'Fitted by prosim fit (least squares, the paper''s eq. 8) to the average of 3 steps over tau in [0, 0.542]
      s: form cwf (exp(-z t) (A cos(w t) + B sin(w t)) + c), COR 0.9991, rms residual 0.0166 rad; chosen by COR
      - 0.001 x coefficients over: sinusoid 0.9941, gaussian 0.9937, fourier2 0.9993, fourier3 1.0000.'
