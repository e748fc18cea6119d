# Broken on purpose (tests/test_config.py): a key given twice (YAML would silently keep the last).
subject: S1
model: prosthetic
model: healthy
