# Broken on purpose (tests/test_config.py): a misspelt key, "controler" for "controller".
subject: S1
model: prosthetic
controler:
  eps: 0.02
