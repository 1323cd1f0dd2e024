# ssf::learned — the libtorch network, training and inference. Torch stays in
# this folder so nothing else pays its build and start-up cost: public headers
# (include/ssf/learned/) are torch-free; torch is used only in src/.
if(SSF_WITH_TORCH)
  ssf_add_library(NAME learned
    SOURCES
      src/network_config.cpp
      src/preprocessing.cpp
      src/training_data.cpp
      src/mirror_augmentation.cpp
      src/network_frame.cpp
      src/training_subset.cpp
      src/network.cpp
      src/archive_format.cpp
      src/checkpoint.cpp
      src/torch_device.cpp
      src/learning_rate_schedule.cpp
      src/trainer.cpp
      src/learned_frontend.cpp
      src/flow_decoder.cpp
      src/flow_loss.cpp
      src/flow_data.cpp
      src/encoder_checkpoint.cpp
      src/flow_pretrainer.cpp
    LINK_PUBLIC ssf::estimator
    LINK_PRIVATE ${TORCH_LIBRARIES} ssf::datasets ssf::degradations yaml-cpp ${OpenCV_LIBS})
  # Flow pretraining reads the simulator's .flo files (flow_ground_truth.h).
  target_link_libraries(ssf_learned PRIVATE ssf::simulator)
  # Tests and benchmarks reach the private (torch) headers.
  set(SSF_LEARNED_PRIVATE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/src CACHE INTERNAL "")
endif()

# Shipped weights (learned/models/<variant>.pt) go beside the installed config, where
# the estimator factory looks for them (<prefix>/share/ssf/models).
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ssf/models FILES_MATCHING PATTERN "*.pt" PATTERN "*.md")
