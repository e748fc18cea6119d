# designs/walking/S1.yaml with a torque-limited prosthetic knee: the knee's torque is clipped at 3 N m/kg of body
# mass and the accelerations follow the clipped torque (controller.saturate, docs/model.md section 8.5). It still
# walks stably and feasibly, and its knee's peak is the limit; at 2.5 N m/kg it falls back on the prosthesis
# (docs/walking.md).
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: powered, alpha: 0.3}   # fraction of the healthy model's ankle torque in PR
  knee: {kp: 1281.86101919, kd: 31.6227766017}   # N m/rad, N m s/rad
controller:
  hip_velocity_scale: 1.0   # the paper as printed
  blend: {fraction: 0.8}
  saturate: true   # clip each joint with a limit below to it
limits:
  torque:
    prosthetic_knee: {value: 3.0, units: N m/kg}   # judged too: a design that needs more is infeasible
