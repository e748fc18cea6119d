# Broken on purpose (tests/test_config.py): an ankle mode that does not exist.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: springy}
