# Selective-fusion network at the size of Chen et al. (CVPR 2019), supplement Table 1:
# FlowNetS at full width on 512x256 RGB pairs, inertial FC 128 + 2-layer BiLSTM 128,
# 2-layer LSTM 512 regressor (unidirectional as in the authors' code), kappa 100 on
# raw units corresponds to a larger weight on rotation than the unit-variance kappa here.
# About 400 training frames/min on 2 CPU cores (DESIGN §7): a GPU job, or a long one.
network:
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
    bidirectional: false
    dropout: 0.2
    streaming: carry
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
  kappa: 1.0
  loss: mse
  nll_weight: 0.1
  seed: 1
  augmentation: all
  augment_probability: 0.5
  mirror_probability: 0.0     # left-right mirrored subsequences (vo.yaml: 0.5)
  threads: 2
  max_frames_per_sequence: 0
