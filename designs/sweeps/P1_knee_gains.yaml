# Prosthetic knee gains Kp x Kd for P1 (subject S1, passive ankle, hip_velocity_scale 2.5): where does the
# walker walk stably, and which gains give the fastest-decaying perturbations (smallest spectral radius)?
# 20 x 20 = 400 designs on log grids around P1's kp = 1000 N m/rad, kd = 50 N m s/rad.
#   prosim sweep designs/sweeps/P1_knee_gains.yaml --out runs/sweeps/P1_knee_gains
base: ../paper/P1.yaml
axes:
  prosthesis.knee.kp: {start: 100, stop: 30000, num: 20, scale: log}   # N m/rad
  prosthesis.knee.kd: {start: 1, stop: 1000, num: 20, scale: log}     # N m s/rad
