# Broken on purpose (tests/test_config.py): a prosthesis segment is given whole, or left out.
subject: S1
model: prosthetic
prosthesis:
  shank: {mass: 2.0}
