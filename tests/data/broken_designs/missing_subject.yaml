# Broken on purpose (tests/test_config.py): no subject with this id exists.
subject: S9
model: healthy
