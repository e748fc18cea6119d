# Sound-side push-off for subject S1: the smallest hip_velocity_scale c (docs/model.md section 8.3) with a stable orbit for P1.
# c = 1.0 is the paper as printed (the walker falls back onto the prosthesis); the paper designs use 2.5.
# Every design starts its orbit search from P1's fixed point (c = 2.5). Since result schema 2 every orbit of
# these sweeps is `infeasible` (the ground would have to pull on the human stance foot, docs/limits.md): the
# smallest c with an orbit is the smallest `infeasible` row of results.csv, not the summary's "stable" range (the spec found 1.9 for S1, 2.1 for S2, 2.2 for S4 and at most 1.9 for S3).
#   prosim sweep designs/sweeps/hip_velocity_scale_S1.yaml --out runs/sweeps/hip_velocity_scale_S1
base: ../paper/P1.yaml
axes:
  controller.hip_velocity_scale: {start: 1.0, stop: 3.0, num: 21}   # steps of 0.1
metrics: false                   # only the verdicts are needed here
