# Broken on purpose (tests/test_config.py): a list at the top level.
- subject: S1
- model: healthy
