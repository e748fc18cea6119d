# Broken on purpose (tests/test_config.py): not valid YAML (an unclosed flow mapping on line 5).
subject: S1
model: prosthetic
prosthesis:
  knee: {kp: 1000.0, kd: 50.0
controller:
  eps: 0.02
