# cmake -P script: install, build the outside consumer, run it.
file(REMOVE_RECURSE ${SSF_SCRATCH})
set(prefix ${SSF_SCRATCH}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${SSF_BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()

# Configures and builds an example from outside the tree against the installed package.
function(build_example name source binary_dir)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${source} -B ${binary_dir}
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring ${name} against the installed package failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${binary_dir} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building ${name} failed (${rc})")
  endif()
endfunction()

build_example(examples/find_package_consumer ${SSF_CONSUMER_SOURCE} ${SSF_SCRATCH}/build)
set(args)
if(EXISTS ${SSF_EUROC_EXCERPT})
  set(args ${SSF_EUROC_EXCERPT})
endif()
execute_process(COMMAND ${SSF_SCRATCH}/build/ssf_consumer ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "projected to 319.5 239.5")
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()

# examples/run_estimator: MSCKF + KLT from the installed package on a sequence the
# installed `ssf simulate` renders (so it runs without ../shared/data too).
if(SSF_RUN_ESTIMATOR_SOURCE)
  build_example(examples/run_estimator ${SSF_RUN_ESTIMATOR_SOURCE} ${SSF_SCRATCH}/build-run-estimator)
  set(sim ${SSF_SCRATCH}/sim_mav)
  execute_process(COMMAND ${prefix}/bin/ssf simulate --profile mav --seed 11 --duration 4 --resolution 192x96 --out ${sim}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed ssf simulate failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${SSF_SCRATCH}/build-run-estimator/ssf_run_estimator ${sim}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  # 4 s at 20 Hz = 81 frames, one pose each from the ground-truth start.
  if(NOT rc EQUAL 0 OR NOT out MATCHES "msckf: 81 frames, 81 poses")
    message(FATAL_ERROR "examples/run_estimator failed (${rc}): ${out}${err}")
  endif()
  string(REGEX MATCH "final position error ([0-9.e+-]+) m" _ "${out}")
  # Measured 0.010 m after 4 s from the true start (192x96 images); 0.1 m would mean it diverged.
  if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER 0.1)
    message(FATAL_ERROR "examples/run_estimator: final position error '${CMAKE_MATCH_1}' m, expected < 0.5 m")
  endif()
endif()

# examples/estimators_by_name: hybrid-soft, optimizer-classical and a YAML-configured msckf
# built by name from the installed package (torch builds: hybrid-soft needs ssf::learned),
# on the same MAV sequence from its ground-truth start.
if(SSF_WITH_TORCH AND SSF_BY_NAME_SOURCE)
  build_example(examples/estimators_by_name ${SSF_BY_NAME_SOURCE} ${SSF_SCRATCH}/build-by-name)
  execute_process(COMMAND ${SSF_SCRATCH}/build-by-name/ssf_estimators_by_name ${sim} ${SSF_BY_NAME_SOURCE}/msckf.yaml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "examples/estimators_by_name failed (${rc}): ${out}${err}")
  endif()
  # Each from the true start over 4 s (81 frames). Final errors measured 2026-12-20:
  # hybrid-soft 0.56 m (the body-frame weights of 2026-12-13), optimizer-classical
  # 0.094 m, msckf 0.0086 m; the limits are about 3x those.
  foreach(check IN ITEMS "hybrid-soft:1.5" "optimizer-classical:0.3" "msckf:0.03")
    string(REPLACE ":" ";" check "${check}")
    list(GET check 0 name)
    list(GET check 1 limit)
    string(REGEX MATCH "${name}: 81 poses, 0 failures, final position error ([0-9.e+-]+) m" _ "${out}")
    if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER ${limit})
      message(FATAL_ERROR "examples/estimators_by_name: ${name} final error '${CMAKE_MATCH_1}' m, expected < ${limit} m")
    endif()
  endforeach()
endif()

# examples/learned_odometry: the shipped soft-fusion model, installed under
# share/ssf/models, run through ssf::learned from outside the tree (torch builds only),
# on a car sequence at the network's input size rendered by the installed `ssf simulate`.
if(SSF_WITH_TORCH AND SSF_LEARNED_ODOMETRY_SOURCE)
  build_example(examples/learned_odometry ${SSF_LEARNED_ODOMETRY_SOURCE} ${SSF_SCRATCH}/build-learned-odometry)
  set(car ${SSF_SCRATCH}/sim_car)
  execute_process(COMMAND ${prefix}/bin/ssf simulate --profile car --seed 11 --duration 6 --resolution 128x64 --out ${car}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed ssf simulate failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${SSF_SCRATCH}/build-learned-odometry/ssf_learned_odometry
                          ${prefix}/share/ssf/models/soft.pt ${car}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  # 6 s at 10 Hz: 61 frames, 60 consecutive pairs.
  if(NOT rc EQUAL 0 OR NOT out MATCHES "learned-soft: 60 measurements")
    message(FATAL_ERROR "examples/learned_odometry failed (${rc}): ${out}${err}")
  endif()
  string(REGEX MATCH "translation error / motion ([0-9.e+-]+)" _ "${out}")
  # The car moves about 1 m per frame; the shipped model measured a ratio of 0.20
  # (2026-12-13). Half the motion would mean the model, its loading or the streaming
  # order is broken. (Rotation is not checked: the car barely turns in 6 s.)
  if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER 0.5)
    message(FATAL_ERROR "examples/learned_odometry: translation error / motion '${CMAKE_MATCH_1}', expected < 0.5")
  endif()
endif()
