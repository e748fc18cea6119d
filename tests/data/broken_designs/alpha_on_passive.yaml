# Broken on purpose (tests/test_config.py): alpha belongs to a powered ankle only.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: passive, alpha: 0.5}
