# The point-foot baseline of the roll-over foot study for subject S1 (issue 17, docs/passive_foot.md): P1's
# passive point-foot ankle, the sound side's push-off c (1.0 to 2.5) with and without position-only blending
# over 0.6 of the step: 2 x 16 = 32 designs, started from P1's fixed point.
#   prosim sweep designs/sweeps/point_foot_S1.yaml --out runs/sweeps/point_foot_S1
base: ../paper/P1.yaml
axes:
  controller.blend.fraction: {values: [0.0, 0.6]}
  controller.hip_velocity_scale: {start: 1.0, stop: 2.5, num: 16}
metrics: false
