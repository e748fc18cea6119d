# Broken on purpose (tests/test_config.py): a negative segment mass.
subject: S1
model: prosthetic
prosthesis:
  thigh: {mass: -1, length: 0.401}
