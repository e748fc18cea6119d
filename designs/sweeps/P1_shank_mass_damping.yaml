# Prosthesis shank mass x knee damping for P1 (S1's own shank is 5.5 kg): from a very light shank to a very
# heavy one, each with knee damping from 0.5 to 500 N m s/rad. P1 omits prosthesis.shank, so the other shank
# fields (length, centre of mass, inertia) are S1's own. Realistic shanks (1-8 kg) walk at every damping
# tried; the map shows where a heavy shank needs damping.
#   prosim sweep designs/sweeps/P1_shank_mass_damping.yaml --out runs/sweeps/P1_shank_mass_damping
base: ../paper/P1.yaml
axes:
  prosthesis.shank.mass: {start: 0.5, stop: 30, num: 15, scale: log}   # kg
  prosthesis.knee.kd: {start: 0.5, stop: 500, num: 12, scale: log}     # N m s/rad
