# The shipped trial's subject fitted with --hip-point midpoint (fukuchi2018-midpoint/, README.md), healthy walker:
# stable but infeasible with the fitted functions (the stance foot would slip just after heel strike); the input
# of prosim tune's tests and of the example in docs/fit.md.
subject: fukuchi2018-midpoint/subject.yaml
model: healthy
