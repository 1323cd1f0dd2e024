# ssf::learned — the libtorch network, training and inference. Torch stays in
# this folder so nothing else pays its build and start-up cost.
