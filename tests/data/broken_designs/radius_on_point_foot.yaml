# Broken on purpose (tests/test_config.py): a radius belongs to a roll-over foot only.
subject: S1
model: prosthetic
prosthesis:
  foot: {shape: point, radius: 0.25}
