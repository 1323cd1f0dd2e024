# ssf::frontends — measurement front ends (KLT tracker, learned relative pose).
# Arrives with the classical-baseline and learned-front-end issues.
