# The base of the roll-over foot study for subject S2 (docs/passive_foot.md; issue 17): P2 (designs/paper/P2.yaml)
# on a passive roll-over prosthetic foot of radius 0.2 m, heel 0.12 m and toe 0.25 m of arc either side of its
# bottom (designs/examples/rollover_P1.yaml), at the paper designs' c = 2.5. Its fixed point seeds every orbit
# search of designs/sweeps/rollover_S2.yaml; it is not a walker to build (the ground pulls in HU).
subject: S2
model: prosthetic
prosthesis:
  ankle: {mode: passive}         # a roll-over foot is passive by construction
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad (as P2)
  foot: {shape: rollover, radius: 0.2, heel: 0.12, toe: 0.25}   # m
controller:
  construction: override
  hip_velocity_scale: 2.5
