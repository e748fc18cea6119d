# S2 with a powered knee-ankle prosthesis that walks feasibly: the paper's c = 1 (no sound-side push-off), a
# powered prosthetic ankle (alpha, docs/model.md section 8.3) and position-only impact-smooth outputs (blend,
# docs/model.md section 8.4). Chosen from the sweep docs/sweeps/walking_S2.yaml (map in docs/walking.md).
subject: S2
model: prosthetic
prosthesis:
  # thigh and shank omitted: the subject's own leg's masses and lengths, as in the paper's P2
  ankle: {mode: powered, alpha: 0.3}   # fraction of the healthy model's ankle torque in PR
  knee: {kp: 1000.0, kd: 100.0}        # N m/rad, N m s/rad
controller:
  hip_velocity_scale: 1.0              # the paper as printed
  blend: {fraction: 0.6}               # blend the post-impact output errors away over 0.6 of the step
