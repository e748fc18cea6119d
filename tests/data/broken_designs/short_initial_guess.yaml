# Broken on purpose (tests/test_config.py): an initial guess needs four angles and four speeds.
subject: S1
model: healthy
initial_guess:
  q: [-0.37, -0.15, -2.32]
  dq: [6.2, -11.4, 3.9, -4.4]
