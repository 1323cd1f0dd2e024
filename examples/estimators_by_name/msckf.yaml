# The MSCKF settings this example changes; every other key keeps its built-in value
# (`ssf run -e msckf --estimator-config` reads the same file, `ssf run --help` lists them).
msckf:
  max_clones: 15
  pixel_noise_px: 1.5
