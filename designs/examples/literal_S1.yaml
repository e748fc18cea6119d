# Example: P1 (subject S1, passive ankle, knee PD) with the HU domain built the paper's literal way: the PD torque
# into the drift, then feedback linearization of the hip velocity, stance knee and swing slope only (docs/model.md section 8.3).
# Expected to fail: verdict falls, reason diverged. Holding the slope with the hip gives the prosthetic knee a
# negative effective inertia, so any positive PD gain runs away within about 10 ms (docs/model.md section 8.3). Kept for study.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: passive}
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad
controller:
  construction: literal
  hip_velocity_scale: 2.5        # as designs/paper/P1.yaml, so only the construction differs
