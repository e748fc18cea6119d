# A healthy walker with human functions fitted to a real person's walking: `prosim fit` on one overground trial
# of Fukuchi et al. 2018 (CC BY 4.0; subjects/fukuchi2018/, docs/fit.md). One domain, feedback linearization of
# the hip velocity, stance knee, swing slope and swing knee (docs/model.md section 8.2); everything else is prosim's default.
# Its verdict and spectral radius are in the README's results table (stable).
subject: fukuchi2018
model: healthy
