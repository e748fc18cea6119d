# A prosthetic design on the --hip-point midpoint subject that prosim tune can make walk: a powered prosthetic
# ankle (a fifth of the healthy ankle's torque, docs/model.md section 8.3) at the paper's hip speed (c = 1).
# With the fitted functions its human stance foot would slip (friction 0.73 needed in HU).
subject: fukuchi2018-midpoint/subject.yaml
model: prosthetic
prosthesis:
  ankle: {mode: powered, alpha: 0.2}
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad
controller:
  construction: override
  hip_velocity_scale: 1.0
