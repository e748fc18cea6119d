# P4: the paper's prosthetic model for subject S4 (Sinnet, Zhao and Ames, Fig. 5a, column P4), as prosim runs it.
# Two domains: HU (standing on the human leg, the prosthesis swinging) and PR (standing on the prosthesis), with
# a passive prosthetic ankle and a PD-controlled prosthetic knee (docs/model.md section 8.3). It walks (a stable orbit)
# but the ground would have to pull on the human stance foot in HU: verdict infeasible (ground_pull), as in the
# README's results table (docs/limits.md).
subject: S4
model: prosthetic
prosthesis:
  # thigh and shank omitted: the prosthesis has the subject's own leg's masses and lengths, the paper's case
  # ("both models have the same mass and length distribution").
  ankle: {mode: passive}
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad (docs/model.md section 8.3; values the paper does not give)
controller:
  construction: override       # the healthy torque, the prosthetic knee's replaced by its PD torque (docs/model.md section 8.3)
  # prosim's construction, not the paper's: the sound (human) side pushes the hip 2.5x faster in HU so the
  # passive-ankle prosthetic step can vault; with 1.0 (the paper as printed) the walker falls back (docs/model.md section 8.3).
  # See designs/paper-as-printed/P4.yaml for the paper's own setting.
  hip_velocity_scale: 2.5
