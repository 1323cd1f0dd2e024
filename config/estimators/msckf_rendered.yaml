# MSCKF settings for the rendered simulator sequences (256x128, tools/msckf_figures.sh):
# first-estimate Jacobians off and a 20-clone window. Measured on 60 s seed-1 sequences
# with ground-truth start (t_rel over 10-80 % of the path): MAV 1.43 %, car 2.63 %,
# handheld 5.15 %; the built-in defaults (FEJ on, 11 clones) give 1.81 %, 2.34 %, 2.76 %,
# so neither is best everywhere. (Both measured before the KLT anchor refinement and the
# 0.7 px feature noise; with those the built-in defaults give MAV 0.71 %, car 0.95 %,
# handheld 1.87 % and are the figures' setting.) Keys: tools/ssf/msckf_config.h.
# Use: ssf run -e msckf DATASET --estimator-config config/estimators/msckf_rendered.yaml ...
msckf:
  first_estimate_jacobians: false
  max_clones: 20
