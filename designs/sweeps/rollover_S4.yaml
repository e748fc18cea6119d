# The roll-over foot study for subject S4 (issue 17, docs/passive_foot.md): P4 on a passive roll-over prosthetic
# foot, its radius (0.05 to 0.5 of the leg length 0.784 m, thigh + shank) against the sound side's push-off c
# (controller.hip_velocity_scale, 1.0 the paper as printed to 2.5 the paper designs'), one map per forward offset
# of the arc's centre (9, 6 and 3 cm behind the ankle, at it, 3 cm ahead) and per blending (off, position-only over 0.6 of the
# step): 5 x 2 x 10 x 16 = 1600 designs. Every search starts from the fixed point of designs/passive_foot/base_S4.yaml.
#   prosim sweep designs/sweeps/rollover_S4.yaml --out runs/sweeps/rollover_S4
base: ../passive_foot/base_S4.yaml
axes:
  prosthesis.foot.offset_forward: {values: [-0.09, -0.06, -0.03, 0.0, 0.03]}   # m, perpendicular to the shank, + forward
  controller.blend.fraction: {values: [0.0, 0.6]}                    # off; position-only over 0.6 of the step
  prosthesis.foot.radius: {values: [0.039, 0.078, 0.118, 0.157, 0.196, 0.235, 0.274, 0.314, 0.353, 0.392]}   # m: 0.05 to 0.5 x 0.784
  controller.hip_velocity_scale: {start: 1.0, stop: 2.5, num: 16}     # steps of 0.1
metrics: false
