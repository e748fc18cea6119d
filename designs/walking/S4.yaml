# S4 with a powered knee-ankle prosthesis that walks stably and within what the ground can do (the default limits):
# the paper's c = 1 (no sound-side push-off), a powered prosthetic ankle (alpha, docs/model.md section 8.3) and
# position-only impact-smooth outputs (blend, docs/model.md section 8.4). Of the 800 designs of the search sweep
# designs/sweeps/walking_S4.yaml, the stable and contact-feasible one whose prosthetic knee needs the least peak
# torque (docs/walking.md, with the map). Its peak torques are still several times a person's: read them.
subject: S4
model: prosthetic
prosthesis:
  # thigh and shank omitted: the subject's own leg's masses and lengths, as in the paper's P4
  ankle: {mode: powered, alpha: 0.3}   # fraction of the healthy model's ankle torque in PR
  knee: {kp: 547.722557505, kd: 10.0}   # N m/rad, N m s/rad (grid values of the sweep)
controller:
  hip_velocity_scale: 1.0   # the paper as printed
  blend: {fraction: 0.6}   # blend the post-impact output errors away over this fraction of the step
