# Sliding-window estimator (estimator/include/ssf/estimator/optimizer/sliding_window_options.h
# has the meaning and unit of every field). Parsed by loadSlidingWindowOptions with range
# checks; these are the built-in defaults. `ssf run -e optimizer-classical|hybrid-*|optimizer-full`
# sets `mode` from the estimator name; sensor calibration comes from the dataset.
# Other top-level sections (other estimators' settings, e.g. `msckf:`) are ignored.
sliding_window:
  mode: classical                  # hybrid | classical | full
  window_size: 10                  # [frames] in the window, each a pose + speed-bias block
  max_imu_gap_s: 0.03              # [s] a larger hole between IMU samples is a missing IMU window
  imu_hole:                        # the unknown motion in a bridged IMU hole: random walks of angular rate / specific force; covariance grows with the hole length, biases keep their information
    angular_acceleration_density: 0.7  # [rad/s^2/sqrt(Hz)] (measured on real EuRoC V1_03 / V2_02)
    jerk_density: 6.0                  # [m/s^3/sqrt(Hz)]
  imu_gap_information_scale: 1.0   # extra share of its information a bridged IMU factor keeps on top of imu_hole (1 = the model alone)
  imu_gated_information_scale: 1.0e-4  # share of its information an IMU factor failing the imu_gate_ratio test keeps
  imu_gate_ratio: 50.0             # an IMU factor whose chi-square after the first solve exceeds this x the window median is down-weighted like a hole (0 disables)
  imu_gate_confidence: 0.9999      #   ... and exceeds the chi-square(15) quantile at this confidence (0 = the ratio alone)
  marginalization_eigenvalue_epsilon: 1.0e-8   # relative; smaller eigenvalues of the prior count as 0
  solver:
    linear_solver: dense_schur     # dense_schur | sparse_schur (SuiteSparse) | dense_qr | sparse_normal_cholesky
    max_iterations: 8              # Levenberg-Marquardt iterations per frame
    max_solver_time_s: 1.0         # [s] wall-time cap per frame (safety only: a binding budget makes results load-dependent)
    num_threads: 1
  learned:                         # the learned relative-pose residual (hybrid, full)
    use_predicted_variance: true   # the network's variance head; else the configured ones
    configured_translation_variance: 1.0e-4   # [m^2] per axis
    configured_rotation_variance: 3.0e-5      # [rad^2] per axis
    min_translation_variance: 1.0e-6          # [m^2] floor
    translation_correlation_frames: 1.0       # translation variance x this: frames over which the network's errors stay correlated (>= 1)
    translation_bias_correlation_frames: 30.0 # the network's slow translation error as a window state, Gauss-Markov with this correlation time [frames] (0 disables; needs translation_correlation_frames 1)
    translation_bias_fraction: 0.9            #   largest share of the translation variance that is the slow part (stationary variance of the state)
    translation_bias_max_std_m: 0.03          #   [m] cap on the state's stationary std per axis (0: none)
    translation_bias_whiteness_frames: 40     #   the slow share measured online over this many pairs (network vs IMU error differences); 0: fixed at the largest
    translation_bias_whiteness_min_samples: 5 #   pairs before that measurement applies
    min_rotation_variance: 1.0e-8             # [rad^2] floor
    image_missing_variance_scale: 100.0       # the network saw a zero image
    imu_missing_variance_scale: 4.0           # the network saw a zero IMU window
    gate: none                     # none | visual: weight w = w_min + (1 - w_min) * visual_selection^gamma
    gate_min_weight: 0.1           # w_min
    gate_exponent: 1.0             # gamma
    loss: huber                    # none | huber | cauchy
    loss_scale: 3.0                # in whitened units
    rotation_consistency_frames: 40      # learned rotation variance >= its measured disagreement with the gyro, drift counted over this many pairs (0 disables)
    rotation_consistency_min_samples: 5  # pairs before that floor applies
    gyro_measured_rotation_variance: 1.0e-2  # [rad^2] floor on learned rotations of pairs the gyro measured (complete, ungated IMU window); 0 disables
    outlier_confidence: 0.9999           # chi-square(6) test at the IMU prediction; a failing measurement is left out (0 disables)
    outlier_velocity_std_mps: 0.5        # [m/s] velocity uncertainty of that prediction
    outlier_max_consecutive: 3           # after this many rejections in a row the next measurement is taken
  visual:                          # inverse-depth reprojection of KLT tracks (classical, full)
    pixel_noise_px: 1.0            # [px] std
    min_track_length: 3            # observations before a track is triangulated
    max_features: 120              # tracks per solve, longest first
    outlier_threshold_px: 3.0      # [px] reprojection error that drops a track after a solve
    marginalize_features: true     # tracks anchored in the marginalized frame go into the prior
    chi2_gating: true              # after a first solve: drop tracks / frames failing the chi-square test, re-solve
    chi2_confidence: 0.999         # gate quantile (tracks are re-tested at every solve)
    frame_outlier_fraction: 0.5    # a frame with more failing observations loses all its visual factors
    frame_min_tracks: 6            # frames with fewer gated observations are never dropped whole
    min_depth_m: 0.2               # [m]
    max_depth_m: 60.0              # [m]
    loss: huber
    loss_scale: 2.0
  initial_std:                     # prior on the first frame (and, inflated, after a re-initialization)
    attitude_rad: 0.01
    position_m: 0.01
    velocity_mps: 0.05
    gyro_bias_radps: 0.005
    accel_bias_mps2: 0.05
    static_velocity_mps: 0.02
  failure:                         # a solution past these is a failure: reported, then re-initialized
    max_speed_mps: 50.0            # [m/s] plausible bound of the platform (lower it per profile: MAV/handheld ~10)
    max_gyro_bias_radps: 0.5
    max_accel_bias_mps2: 2.0
    max_acceleration_mps2: 100.0   # largest |v_k - v_k-1| / dt between window frames
    max_imu_accel_mps2: 200.0      # larger IMU readings are dropped as implausible
    max_imu_gyro_radps: 40.0
    reinit_std_inflation: 10.0
    max_position_jump_m: 1.0       # [m] newest solved position vs its IMU prediction
    max_mean_chi2: 100.0           # 2 * final cost / residual dimensions (about 1 when consistent)
    max_starved_frames: 20         # consecutive frames that saw >= starvation_min_observed features
    starvation_min_observed: 20    #   but kept < starvation_min_tracks in the solve: visual-inertial divergence
    starvation_min_tracks: 5
    learned_divergence_frames: 20        # hybrid: this many recent frames ...
    learned_divergence_rejections: 10    #   with at least this many learned measurements failing the outlier test: divergence, re-initialize (0 frames disables)
  initialization: static           # unless --init ground-truth: static | dynamic | auto (dynamic needs the KLT
                                   #   tracks: classical and full modes); `ssf run --init` overrides
  static_init:                     # static and auto
    window_s: 1.0
    max_accel_std: 1.5
    max_gyro_std: 0.1
    gravity_tolerance: 0.5
  dynamic_init:                    # dynamic and auto (estimator/include/ssf/estimator/dynamic_initializer.h)
    window_s: 1.0                  # frames over this span form the problem [s]
    min_frames: 5
    min_features: 20               # seen in at least min_observations frames
    min_observations: 4
    min_parallax_deg: 1.25         # mean angle a track's ray turns over the window, less is too little parallax
    max_gravity_error: 2           # the linear solution's |g| off by more: the window disagrees [m/s^2]
    max_reprojection_rms_px: 2     # after refinement, more: the window disagrees
    pixel_std_px: 1                # tracking noise for the start's own uncertainty
    attitude_std_rad: 0.03         # handed to the window; a start less sure is refused
    velocity_std_mps: 0.3
  # Zero-velocity factors (estimator/include/ssf/estimator/zero_velocity_detector.h): a frame
  # is still when the IMU since the previous frame passes a chi-square test for rest (gyro -
  # bias, accel - bias - gravity; variances from imu_noise x imu_noise_multiplier plus the
  # prior's bias/attitude stds) AND the median feature displacement is below
  # max_disparity_px (the IMU alone cannot tell rest from constant velocity; the hybrid,
  # without tracks, has the IMU vote only). A still frame gets v = 0 and "no motion since
  # the previous frame" factors, and does not count towards visual starvation; counted as
  # the diagnostics' zero_velocity_frames. Default: at the start only (until the first
  # moving frame after each start), a vibration-tolerant IMU vote (the real MAV on the
  # ground vibrates ~30x above its noise model) that would be unsafe in flight.
  zero_velocity:
    enabled: true
    imu_noise_multiplier: 30.0     # vibration at rest above the sensor noise
    chi2_confidence: 0.99
    chi2_multiplier: 1.0           # 0: IMU vote off (image only)
    min_imu_samples: 3
    max_disparity_px: 1.0          # 0: image vote off (IMU only)
    min_common_features: 10
    max_speed_mps: 0.5             # never still above this estimated speed
    update_gyro_bias: false        # also mean gyro = b_g at rest
    velocity_noise_multiplier: 1.0
    only_at_start: true            # false: at every stop (set imu_noise_multiplier to the platform's vibration)
    disparity_from_last_frame: true  # image vote against the previous frame (a still real camera's tracks creep)
