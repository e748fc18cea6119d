# Broken on purpose (tests/test_config.py): model is healthy or prosthetic.
subject: S1
model: amputee
solver: {method: RK4, rtol: 1e-20}
