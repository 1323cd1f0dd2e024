# `ssf run` end to end as processes (cmake -P): simulate a short MAV sequence, run an
# estimator on it and check the trajectory, the diagnostics JSON and the ATE that
# `ssf evaluate` reports. Arguments: -DSSF=<ssf binary> -DWORK=<folder> -DCASE=<case>.
#   simulate  writes WORK/mav (the fixture the other cases need)
#   msckf_gt  MSCKF from ground truth: one pose per frame, no failures, ATE bound
#   degraded  MSCKF on the `all` preset, seed 3: finishes, exit 0, failures counted
#   bad_path  a missing dataset exits non-zero naming the path
cmake_minimum_required(VERSION 3.19)  # string(JSON)

function(run_ok)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

# Data rows of a file: lines that are neither empty nor comments.
function(count_rows file out_var)
  file(STRINGS "${file}" lines REGEX "^[^#]")
  list(LENGTH lines n)
  set(${out_var} ${n} PARENT_SCOPE)
endfunction()

function(json_get out_var file)
  file(READ "${file}" text)
  string(JSON value GET "${text}" ${ARGN})
  set(${out_var} "${value}" PARENT_SCOPE)
endfunction()

set(dataset "${WORK}/mav")
set(gt "${dataset}/mav0/state_groundtruth_estimate0/data.csv")

if(CASE STREQUAL "simulate")
  file(REMOVE_RECURSE "${WORK}")
  file(MAKE_DIRECTORY "${WORK}")
  run_ok("${SSF}" simulate --profile mav --seed 5 --duration 8 --resolution 256x128 --out "${dataset}")

elseif(CASE STREQUAL "msckf_gt")
  set(traj "${WORK}/msckf_gt.txt")
  set(diag "${WORK}/msckf_gt.json")
  file(REMOVE "${traj}" "${diag}")
  run_ok("${SSF}" run --estimator msckf "${dataset}" --out "${traj}" --init ground-truth --diagnostics "${diag}")
  # cam0/data.csv has a header line starting with '#': its data rows are the frames.
  count_rows("${dataset}/mav0/cam0/data.csv" frames)
  count_rows("${traj}" poses)
  if(NOT poses EQUAL frames)
    message(FATAL_ERROR "expected one pose per frame from ground-truth init: ${frames} frames, ${poses} poses")
  endif()
  json_get(failures "${diag}" failures)
  json_get(from_gt "${diag}" initialized_from_ground_truth)
  json_get(diag_frames "${diag}" frames)
  json_get(diag_poses "${diag}" poses)
  if(NOT failures EQUAL 0 OR NOT from_gt STREQUAL "ON" OR NOT diag_frames EQUAL frames OR NOT diag_poses EQUAL poses)
    message(FATAL_ERROR "diagnostics: failures=${failures} initialized_from_ground_truth=${from_gt} "
                        "frames=${diag_frames} (want ${frames}) poses=${diag_poses} (want ${poses})")
  endif()
  set(eval "${WORK}/msckf_gt_eval.json")
  run_ok("${SSF}" evaluate --gt "${gt}" --gt-format euroc --est "${traj}" --est-format tum --align posyaw --json "${eval}")
  json_get(ate "${eval}" metrics ate translation rmse)
  # Measured 0.027 m (posyaw ATE RMSE over 8 s, 161 frames); the bound is ~2x that.
  # IMU dead reckoning from the same start gives 0.052 m, so the bound still asks the
  # camera updates to help.
  if(NOT ate LESS 0.05)
    message(FATAL_ERROR "MSCKF ATE (posyaw) ${ate} m, expected < 0.05 m")
  endif()
  message(STATUS "MSCKF ATE (posyaw) ${ate} m")

elseif(CASE STREQUAL "degraded")
  set(traj "${WORK}/msckf_all.txt")
  set(diag "${WORK}/msckf_all.json")
  file(REMOVE "${traj}" "${diag}")
  run_ok("${SSF}" run --estimator msckf "${dataset}" --out "${traj}" --init ground-truth --degrade all --seed 3
         --diagnostics "${diag}")
  count_rows("${dataset}/mav0/cam0/data.csv" frames)
  count_rows("${traj}" poses)
  json_get(failures "${diag}" failures)
  json_get(events "${diag}" failure_events)
  string(JSON n_events LENGTH "${events}")
  json_get(missing "${diag}" frames_missing)
  json_get(seed "${diag}" degradation seed)
  # Missing frames still get a pose (propagated), so every frame is in the trajectory.
  if(NOT poses EQUAL frames OR NOT failures EQUAL n_events OR NOT missing GREATER 0 OR NOT seed EQUAL 3)
    message(FATAL_ERROR "degraded run: ${poses} poses for ${frames} frames, failures=${failures} "
                        "events=${n_events} frames_missing=${missing} seed=${seed}")
  endif()
  message(STATUS "degraded run: ${missing} frames missing, ${failures} failures")

elseif(CASE STREQUAL "bad_path")
  set(missing_path "${WORK}/no_such_dataset")
  execute_process(COMMAND "${SSF}" run --estimator msckf "${missing_path}" --out "${WORK}/never.txt"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "a missing dataset must exit non-zero")
  endif()
  string(FIND "${err}" "${missing_path}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the error does not name the path '${missing_path}':\n${err}")
  endif()
  if(EXISTS "${WORK}/never.txt")
    message(FATAL_ERROR "a failed run must not write its trajectory")
  endif()

else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
