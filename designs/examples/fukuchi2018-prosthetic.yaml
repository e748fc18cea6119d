# The paper's prosthetic model (docs/model.md section 8.3) on a subject fitted from a real person's walking: `prosim fit` on one
# overground trial of Fukuchi et al. 2018 (CC BY 4.0; subjects/fukuchi2018/, docs/fit.md). The prosthesis has
# the fitted leg's masses and lengths. It walks (a stable orbit) but, like the paper's P1-P4, the ground would
# have to pull on the human stance foot: verdict infeasible (ground_pull), the README's results table.
subject: fukuchi2018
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
