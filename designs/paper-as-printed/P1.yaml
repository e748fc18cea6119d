# P1 as printed: the paper's prosthetic model for subject S1 exactly as the paper states it (hip velocity
# scale 1.0). Expected to FAIL: verdict falls, reason fell_back (docs/model.md section 8.3), kept to show why prosim's designs in
# designs/paper/ add a sound-side push-off.
# Why: with a passive prosthetic ankle no internal torque can change the angular momentum about the prosthetic
# foot, so the prosthetic step (PR) must vault on the momentum the human step (HU) leaves it. A HU step that
# tracks the paper's hip speed, followed by a plastic foot impact, leaves only about half the momentum needed to
# carry the hip over the prosthetic foot (post-impact hip speed 0.54-1.12 m/s where about 1.3 m/s is needed),
# so the hip stops and falls back, whatever the knee gains or eps. A powered ankle or hip_velocity_scale of
# about 2 or more closes the orbit (docs/model.md section 8.3).
subject: S1
model: prosthetic
prosthesis:
  # thigh and shank omitted: the prosthesis has the subject's own leg's masses and lengths, the paper's case
  # ("both models have the same mass and length distribution").
  ankle: {mode: passive}
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad (docs/model.md section 8.3; values the paper does not give)
controller:
  construction: override       # the healthy torque, the prosthetic knee's replaced by its PD torque (docs/model.md section 8.3)
  hip_velocity_scale: 1.0   # the paper as printed
