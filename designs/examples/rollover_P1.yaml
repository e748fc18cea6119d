# P1 (designs/paper/P1.yaml) on a roll-over prosthetic foot (docs/model.md section 3a): an arc of radius 0.2 m fixed
# to the prosthetic shank, its bottom at the ankle (offset_up = radius, the leg keeps its length), rolling 0.12 m
# back and 0.25 m forward of its bottom. An example of the field, not a study (issue 17, item 4): the sound side
# still pushes at c = 2.5, so in HU the ground would have to pull and hold the human foot as for P1: infeasible
# (ground_pull, slips), with a stable orbit (spectral radius 0.054); standing on the prosthesis the contact rolls
# about 0.21 m along the ground and the ground pushes throughout (README's results table).
# With the subject's own heel (0.064 m) this arc is too short behind: the prosthesis lands with its shank further
# back than the arc reaches and the walker falls, rolled_off_foot.
subject: S1
model: prosthetic
prosthesis:
  ankle: {mode: passive}         # a roll-over foot is passive by construction
  knee: {kp: 1000.0, kd: 50.0}   # N m/rad, N m s/rad
  foot: {shape: rollover, radius: 0.2, heel: 0.12, toe: 0.25}   # m
controller:
  construction: override
  hip_velocity_scale: 2.5
