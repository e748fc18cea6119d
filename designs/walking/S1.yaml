# S1 with a powered knee-ankle prosthesis that walks stably and within what the ground can do (the default limits):
# the paper's c = 1 (no sound-side push-off), a powered prosthetic ankle (alpha, docs/model.md section 8.3) and
# position-only impact-smooth outputs (blend, docs/model.md section 8.4). Of the 800 designs of the search sweep
# designs/sweeps/walking_S1.yaml, the stable and contact-feasible one whose prosthetic knee needs the least peak
# torque (docs/walking.md, with the map). Its peak torques are still several times a person's: read them.
subject: S1
model: prosthetic
prosthesis:
  # thigh and shank omitted: the subject's own leg's masses and lengths, as in the paper's P1
  ankle: {mode: powered, alpha: 0.3}   # fraction of the healthy model's ankle torque in PR
  knee: {kp: 1281.86101919, kd: 31.6227766017}   # N m/rad, N m s/rad (grid values of the sweep)
controller:
  hip_velocity_scale: 1.0   # the paper as printed
  blend: {fraction: 0.8}   # blend the post-impact output errors away over this fraction of the step
