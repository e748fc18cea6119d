# Broken on purpose (tests/test_config.py): hip_velocity_scale and construction apply to prosthetic designs only.
subject: S1
model: healthy
controller:
  construction: literal
  hip_velocity_scale: 2.5
