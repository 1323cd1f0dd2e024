# The shipped vision-only model (learned/train_shipped.sh trains `vo` from this file):
# the default network and training, with two changes measured on the held-out KITTI /
# EuRoC / simulated long sequences (learned/models/README.md, "Mirrored training and
# mirror averaging for vo"). Without an IMU the model's heading and speed come from the
# images alone, and over distance its turning bias and rotation error dominate.
base: default.yaml
network:
  fusion:
    variant: vo
training:
  kappa: 4.0                  # rotation weighs 4x: vo's heading drift is its segment error
  mirror_probability: 0.5     # half the subsequences left-right mirrored; inference then
                              # averages each pair with its mirror (learned_frontend.h)
