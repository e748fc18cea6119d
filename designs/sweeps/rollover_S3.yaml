# The roll-over foot study for subject S3 (issue 17, docs/passive_foot.md): P3 on a passive roll-over prosthetic
# foot, its radius (0.05 to 0.5 of the leg length 0.768 m, thigh + shank) against the sound side's push-off c
# (controller.hip_velocity_scale, 1.0 the paper as printed to 2.5 the paper designs'), one map per forward offset
# of the arc's centre (9, 6 and 3 cm behind the ankle, at it, 3 cm ahead) and per blending (off, position-only over 0.6 of the
# step): 5 x 2 x 10 x 16 = 1600 designs. Every search starts from the fixed point of designs/passive_foot/base_S3.yaml.
#   prosim sweep designs/sweeps/rollover_S3.yaml --out runs/sweeps/rollover_S3
base: ../passive_foot/base_S3.yaml
axes:
  prosthesis.foot.offset_forward: {values: [-0.09, -0.06, -0.03, 0.0, 0.03]}   # m, perpendicular to the shank, + forward
  controller.blend.fraction: {values: [0.0, 0.6]}                    # off; position-only over 0.6 of the step
  prosthesis.foot.radius: {values: [0.038, 0.077, 0.115, 0.154, 0.192, 0.23, 0.269, 0.307, 0.346, 0.384]}   # m: 0.05 to 0.5 x 0.768
  controller.hip_velocity_scale: {start: 1.0, stop: 2.5, num: 16}     # steps of 0.1
metrics: false
