# The search for S2 prosthetic designs that walk stably and feasibly (issue: walkers a designer can believe):
# the powered ankle's alpha x the blend fraction x the prosthetic knee's gains, 8 x 4 x 5 x 5 = 800 designs
# around designs/walking/S2.yaml (c = 1, the paper's hip speed). Map and results: docs/walking.md.
#   prosim sweep designs/sweeps/walking_S2.yaml --out runs/sweeps/walking_S2
base: ../walking/S2.yaml
axes:
  prosthesis.ankle.alpha: {values: [0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5]}   # fraction of the healthy ankle torque
  controller.blend.fraction: {values: [0.0, 0.3, 0.6, 0.8]}                      # fraction of the step's phase span
  prosthesis.knee.kp: {start: 100, stop: 3000, num: 5, scale: log}               # N m/rad
  prosthesis.knee.kd: {start: 1, stop: 100, num: 5, scale: log}                  # N m s/rad
