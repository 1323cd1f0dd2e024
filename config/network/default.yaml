# Selective-fusion network, small CPU model (trains in minutes on 2 cores).
# Form: learned/include/ssf/learned/network_config.h. Paper size: paper.yaml.
network:
  # camera: IMU input and pose output in the camera frame, z forward on every rig
  # (learned/src/network_frame.h); body: the body / IMU axes (models before 2026-12-19).
  frame: camera
  visual:
    image_width: 128          # px, network input (multiple of 64)
    image_height: 64          # px
    color: false              # gray: 2 stacked channels
    channel_multiplier: 0.25  # FlowNetS widths x 0.25 (16 .. 256 channels)
    feature_size: 128         # a_V length (paper 256)
  inertial:
    window_samples: 10        # IMU window resampled to 10 samples (200 Hz/20 Hz and 100 Hz/10 Hz alike)
    fc_size: 64               # per-sample FC (paper 128)
    hidden_size: 64           # BiLSTM hidden per direction (paper 128) -> a_I of 128
    layers: 2
    dropout: 0.2
  fusion:
    variant: soft             # vo | direct | soft | hard (ssf train --variant overrides)
    temperature_start: 1.0    # Gumbel-softmax, hard only
    temperature_end: 0.5
    anneal_epochs: 3
  regressor:
    hidden_size: 128          # LSTM hidden (paper 512)
    layers: 2
    bidirectional: false      # causal: streams with a carried hidden state
    dropout: 0.2
    streaming: carry          # carry | window (re-run over the last `window` frames)
    window: 8
training:
  sequence_length: 8          # frame pairs per subsequence
  stride: 8                   # frames between subsequence starts
  batch_size: 8
  epochs: 8                   # about 2 h per variant on one core over the 172k pairs
  patience: 3                 # early stopping
  learning_rate: 0.0003       # Adam peak (1e-3 diverged after 3-8k steps on the full data; learned/README.md)
  # cosine: from learning_rate to learning_rate_final over the whole run. At a constant
  # 1e-3 the 50k- and 172k-pair runs collapsed to "no motion" after 4,000-8,000 steps
  # (learned/models/README.md); the old 13k-pair recipe never ran that many.
  lr_schedule: cosine
  learning_rate_final: 0.00001
  weight_decay: 0.0
  grad_clip: 5.0
  kappa: 1.0                  # MSE(t) + kappa MSE(r), each in units of loss_scale
  # global: residuals over the training set's target std per camera-frame axis (so the
  # MAV's lateral and vertical axes share the car's lateral and vertical scale); sequence:
  # over the RMS step of the pair's own sequence, which trained less stably and gave a
  # higher rotation error on validation (learned/models/README.md).
  loss_scale: global
  step_scale_floor: 0.0       # sequence only: floor as a fraction of the set's RMS step
  loss: mse                   # mse (+ nll_weight x NLL for the variance head) | nll
  nll_weight: 0.1
  seed: 1
  augmentation: all           # degradation preset drawn on the fly: none | vision | all
  augment_probability: 0.5    # fraction of subsequences drawn degraded
  # Left-right mirrored subsequences, for every variant; inference then averages each
  # pair with its mirror (learned_frontend.h), which cancels a constant turn bias.
  mirror_probability: 0.5
  threads: 2
  max_frames_per_sequence: 0  # 0 = all
  max_train_pairs: 0          # 0 = all; N = a nested seeded subset (learning curves)
