# The prosthetic example (designs/examples/fukuchi2018-prosthetic.yaml) on the --hip-point midpoint subject; its
# hip moves at 2.5 x the fitted speed (controller.hip_velocity_scale) and the ground has to pull (docs/fit.md).
subject: fukuchi2018-midpoint/subject.yaml
model: prosthetic
prosthesis:
  # thigh and shank omitted: the prosthesis is the subject's own leg, the paper's case.
  ankle: {mode: passive}
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad (docs/model.md section 8.3)
controller:
  construction: override
  # prosim's sound-side push-off, as designs/paper/P1.yaml: with 1.0 (the paper as printed) this walker falls
  # back in PR too; a powered ankle ({mode: powered, alpha: 0.5}) with 1.0 also walks.
  hip_velocity_scale: 2.5
