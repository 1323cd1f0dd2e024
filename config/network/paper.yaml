# Selective-fusion network at the size of Chen et al. (CVPR 2019, supplement Table 1),
# runnable unchanged: `ssf train --config config/network/paper.yaml --variant soft ...`
# (learned/README.md, "The paper-faithful configuration": every deviation of
# default.yaml from this file, and what it buys).
#   visual:    FlowNetS at full width on 512x256 RGB pairs -> 256-d feature
#   inertial:  FC 128 per sample + 2-layer BiLSTM 128
#   regressor: 2-layer bidirectional LSTM 512 over the 8-pair window
#   loss:      the authors' MSE on raw metres and radians with kappa = 100; Adam 1e-4
# About 2 training pairs per second on the 2 CPU cores: a GPU job (--device cuda).
network:
  frame: camera               # KITTI's ground truth is the camera's; every rig shares it
  visual:
    image_width: 512
    image_height: 256
    color: true
    channel_multiplier: 1.0
    feature_size: 256
  inertial:
    window_samples: 10
    fc_size: 128
    hidden_size: 128
    layers: 2
    dropout: 0.2
  fusion:
    variant: soft
    temperature_start: 1.0
    temperature_end: 0.5
    anneal_epochs: 20
  regressor:
    hidden_size: 512
    layers: 2
    bidirectional: true       # as the paper; inference then re-runs the last `window` pairs
    dropout: 0.2
    streaming: window
    window: 8
training:
  sequence_length: 8
  stride: 4
  batch_size: 8
  epochs: 100
  patience: 10
  learning_rate: 0.0001       # Adam, as the paper
  lr_schedule: constant       # as the paper
  weight_decay: 0.0
  grad_clip: 5.0
  kappa: 100.0                # the authors' rotation weight, on raw units
  loss_scale: raw             # metres and radians, no normalization
  step_scale_floor: 0.0
  loss: mse
  nll_weight: 0.1
  seed: 1
  augmentation: all
  augment_probability: 0.5
  mirror_probability: 0.0     # the paper does not mirror
  threads: 2
  max_frames_per_sequence: 0
  max_train_pairs: 0
