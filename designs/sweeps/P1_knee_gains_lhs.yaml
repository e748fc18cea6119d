# The knee gains of P1_knee_gains.yaml, sampled instead of gridded: 200 Latin-hypercube samples of the same
# ranges (log-uniform, as the axes' scale says), reproducible through the seed.
#   prosim sweep designs/sweeps/P1_knee_gains_lhs.yaml --out runs/sweeps/P1_knee_gains_lhs
base: ../paper/P1.yaml
axes:
  prosthesis.knee.kp: {start: 100, stop: 30000, scale: log}   # N m/rad
  prosthesis.knee.kd: {start: 1, stop: 1000, scale: log}      # N m s/rad
samples: {n: 200, method: lhs, seed: 1}
