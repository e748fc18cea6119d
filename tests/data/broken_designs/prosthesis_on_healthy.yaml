# Broken on purpose (tests/test_config.py): a prosthesis on a healthy design.
subject: S1
model: healthy
prosthesis:
  ankle: {mode: passive}
