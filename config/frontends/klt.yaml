# KLT feature front end (frontends/include/ssf/frontends/klt_options.h has the meaning
# and unit of every field). Parsed by loadFeatureTrackerOptions with range checks;
# these are the built-in defaults, tuned for 752x480 EuRoC images at 20 Hz.
type: klt
klt:
  # feature budget and grid
  max_features: 200          # [features]
  cell_size_px: 32           # [px]; cells that lack features are refilled
  min_distance_px: 15        # [px] between features
  border_px: 12              # [px]; keep above lk_window_px / 2
  # corner detection
  detector: fast             # gftt | fast
  gftt_quality: 0.01         # relative to the best corner of the cell
  gftt_block_size: 3         # [px]
  fast_threshold: 10         # [grey levels]
  # pyramidal Lucas-Kanade
  lk_window_px: 15           # [px], odd
  lk_pyramid_levels: 3       # levels above the full image
  lk_max_iterations: 30
  lk_epsilon_px: 0.01        # [px]
  lk_min_eigenvalue: 0.0001
  # anchor refinement: affine LK of each track against its anchor patch (the frame it
  # was detected or last re-anchored in), started at the frame-to-frame result
  anchor_refinement: true
  anchor_max_age_frames: 10          # [frames]; re-anchor after this many tracked frames
  anchor_max_correction_px: 1.0      # [px]; drop when the refinement moves a track further
  anchor_pyramid_levels: 1           # translation-only refinement (anchor_affine: false) only
  anchor_affine: true                # affine patch warp instead of translation-only LK
  anchor_reanchor_on_failure: false  # true: keep failed refinements at the frame-to-frame position
  anchor_max_deformation: 0.5        # max |A - I| of the affine warp
  anchor_max_iterations: 30          # affine refinement: Gauss-Newton iterations
  anchor_epsilon_px: 0.01            # [px] affine refinement: stop below this step
  # outlier rejection
  forward_backward_check: true
  fb_threshold_px: 0.5       # [px]
  ransac: true
  ransac_threshold_px: 1.0   # [px] at the mean focal length
  ransac_confidence: 0.999
  ransac_max_iterations: 500
  # preprocessing
  equalization: none         # none | histogram | clahe
  clahe_clip_limit: 2.0
  clahe_tiles: 8
