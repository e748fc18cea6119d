# Broken on purpose (tests/test_config.py): a powered ankle needs alpha.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: powered}
