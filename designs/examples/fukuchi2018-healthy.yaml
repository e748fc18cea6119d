# A healthy walker with human functions fitted to a real person's walking: `prosim fit` on one overground trial
# of Fukuchi et al. 2018 (CC BY 4.0; subjects/fukuchi2018/, docs/fit.md). One domain, feedback linearization of
# the hip velocity, stance knee, swing slope and swing knee (docs/model.md section 8.2); everything else is prosim's default.
# Expected: stable (spectral radius about 0.12; steps of 0.61 s and 0.61 m, longer than the person's 0.54 s).
subject: fukuchi2018
model: healthy
