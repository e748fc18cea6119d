# H1: the paper's healthy model for subject S1 (Sinnet, Zhao and Ames, Fig. 5a, column H1).
# One domain, feedback linearization of the hip velocity, stance knee, swing slope and swing knee through all
# four joints (docs/model.md section 8.2). Everything but the subject is prosim's default (eps 0.02 s, DOP853, rtol 1e-8).
subject: S1
model: healthy
