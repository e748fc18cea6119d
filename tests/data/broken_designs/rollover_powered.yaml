# Broken on purpose (tests/test_config.py): a roll-over foot is rigid on the shank, so its ankle cannot be powered.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: powered, alpha: 0.3}
  foot: {shape: rollover, radius: 0.25}
