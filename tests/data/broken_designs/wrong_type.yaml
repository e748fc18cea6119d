# Broken on purpose (tests/test_config.py): text where a number is expected.
subject: S1
model: prosthetic
prosthesis:
  knee: {kp: "stiff", kd: 50.0}
