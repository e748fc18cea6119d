# Example: subject S1 with a lighter, powered knee-ankle prosthesis. It walks: `prosim simulate` finds a stable
# orbit (spectral radius 0.150 with prosim 0.1.0); compare its metrics with designs/paper/P1.yaml.
# A realistic device rather than the paper's copy of the human leg: the prosthetic "thigh" is the socket with the
# residual limb, still heavy; the shank with the foot is a powered knee-ankle unit of about 2-2.5 kg, its mass
# nearer the knee. The powered ankle supplies half the healthy model's ankle torque in PR (docs/model.md section 8.3), which closes
# the orbit without a sound-side push-off, so hip_velocity_scale stays at 1.0.
subject: S1
model: prosthetic
prosthesis:
  thigh: {mass: 6.0, length: 0.401, com: 0.45, inertia: 0.0}   # kg, m, fraction from the hip, kg m^2
  shank: {mass: 2.2, length: 0.436, com: 0.4, inertia: 0.05}   # kg, m, fraction from the knee, kg m^2
  ankle: {mode: powered, alpha: 0.5}   # fraction of the healthy ankle torque
  knee: {kp: 1000.0, kd: 50.0}         # N m/rad, N m s/rad
controller:
  construction: override
  hip_velocity_scale: 1.0   # the powered ankle closes the orbit (docs/model.md section 8.3)
