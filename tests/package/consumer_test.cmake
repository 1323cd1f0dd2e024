# cmake -P script: install, build the outside consumer, run it.
file(REMOVE_RECURSE ${SSF_SCRATCH})
set(prefix ${SSF_SCRATCH}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${SSF_BUILD_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SSF_CONSUMER_SOURCE} -B ${SSF_SCRATCH}/build
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer against the installed package failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${SSF_SCRATCH}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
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
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SSF_RUN_ESTIMATOR_SOURCE} -B ${SSF_SCRATCH}/build-run-estimator
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring examples/run_estimator against the installed package failed (${rc})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${SSF_SCRATCH}/build-run-estimator RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building examples/run_estimator failed (${rc})")
  endif()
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
  # Measured 0.12 m after 4 s from the true start (192x96 images); 0.5 m would mean it diverged.
  if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER 0.5)
    message(FATAL_ERROR "examples/run_estimator: final position error '${CMAKE_MATCH_1}' m, expected < 0.5 m")
  endif()
endif()
