# `ssf compare` end to end as processes (cmake -P) on config/experiments/quick.yaml.
# Arguments: -DSSF=<ssf binary> -DWORK=<folder> -DEXPERIMENT=<quick.yaml> -DCASE=<case>
#   [-DCHROMIUM=<chromium executable>]
#   quick       first run: every run executed (none cached), report with tables (CSV and
#               LaTeX) and linked figures, the unregistered estimator is a Fail row with its reason
#   rerun       same command again: every run comes from the cache and the report is
#               byte-identical; then --fresh recomputes everything: still identical
#               (the estimators are deterministic and timings stay out of the report)
#   shard       --shard 1/2 and 2/2 into one cache, then --report-only: byte-identical to quick
#   bad_yaml    a broken experiment exits 2 naming file, line and key
#   screenshot  headless Chromium renders report.html to a PNG, and in a copy of the page a
#               script checks that every <img> loaded and the headline table is there
#               (skipped without chromium)
cmake_minimum_required(VERSION 3.19)  # string(JSON)

function(run_ok)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

function(json_get out_var file)
  file(READ "${file}" text)
  string(JSON value GET "${text}" ${ARGN})
  set(${out_var} "${value}" PARENT_SCOPE)
endfunction()

function(expect_contains file needle)
  file(READ "${file}" text)
  string(FIND "${text}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${file} does not contain '${needle}'")
  endif()
endfunction()

# Every deterministic output of the report: pages, data and table CSVs.
function(snapshot dir out_var)
  file(GLOB tables RELATIVE "${dir}" "${dir}/tables/*.csv" "${dir}/tables/*.tex")
  list(SORT tables)
  set(hashes "")
  foreach(f report.md report.json ${tables})
    file(SHA256 "${dir}/${f}" h)
    string(APPEND hashes "${f} ${h}\n")
  endforeach()
  set(${out_var} "${hashes}" PARENT_SCOPE)
endfunction()

set(out "${WORK}/quick")
# car: normal x 1 + all x 2 seeds + missing_image x 2 seeds + the missing_rate sweep (rate 0 x 1,
# 0.2 and 0.4 x 2 seeds; rate 0 and 0.2 share the normal and missing_image runs); mav: normal
# + all x 2; 3 estimators.
set(expected_runs 39)

if(CASE STREQUAL "quick")
  file(REMOVE_RECURSE "${WORK}")
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${out}" --jobs 2)
  message(STATUS "${last_output}")
  json_get(total "${out}/timings.json" runs_total)
  json_get(cached "${out}/timings.json" runs_cached)
  if(NOT total EQUAL expected_runs OR NOT cached EQUAL 0)
    message(FATAL_ERROR "first comparison: ${total} runs (want ${expected_runs}), ${cached} cached (want 0)")
  endif()
  # neural-soft exists only in libtorch builds; elsewhere it must be a Fail row saying so.
  execute_process(COMMAND "${SSF}" run --help OUTPUT_VARIABLE help)
  string(FIND "${help}" "neural-soft" have_neural)
  set(needles "<table" "Table 1" "Tables 2" "Table 5" "src=\"figures/")
  if(have_neural EQUAL -1)
    list(APPEND needles "Failed runs" "not built: 'neural-soft' is not registered")
  endif()
  foreach(needle ${needles})
    expect_contains("${out}/report.html" "${needle}")
  endforeach()
  expect_contains("${out}/report.md" "| msckf |")
  # The page links its PNGs (WriteOptions::self_contained is off) and every table has its .tex.
  file(READ "${out}/report.html" html)
  string(FIND "${html}" "data:image/png;base64," embedded)
  if(NOT embedded EQUAL -1)
    message(FATAL_ERROR "report.html embeds PNGs; it should link figures/<id>.png")
  endif()
  file(GLOB table_csv "${out}/tables/*.csv")
  file(GLOB table_tex "${out}/tables/*.tex")
  list(LENGTH table_csv n_csv)
  list(LENGTH table_tex n_tex)
  if(n_csv EQUAL 0 OR NOT n_csv EQUAL n_tex)
    message(FATAL_ERROR "tables/ has ${n_csv} CSV and ${n_tex} LaTeX files (want one .tex per .csv)")
  endif()
  # Every trajectory figure (2 datasets: 3 + 2 conditions) and the error-over-distance ones.
  file(GLOB pngs "${out}/figures/*.png")
  list(LENGTH pngs n_png)
  if(n_png LESS 7)
    message(FATAL_ERROR "expected >= 7 figures, got ${n_png}")
  endif()
  # The comparison's numbers equal what `ssf run` + `ssf evaluate` compute independently
  # for the same run (MSCKF, clean car, ground-truth start, posyaw alignment).
  file(GLOB car_dataset LIST_DIRECTORIES true "${out}/datasets/car-*")
  list(FILTER car_dataset EXCLUDE REGEX "partial")
  run_ok("${SSF}" run -e msckf "${car_dataset}" --init ground-truth --out "${WORK}/msckf_car.tum")
  run_ok("${SSF}" evaluate --gt "${car_dataset}/mav0/state_groundtruth_estimate0/data.csv" --gt-format euroc
         --est "${WORK}/msckf_car.tum" --est-format tum --align posyaw --kitti-lengths 5 10 --rpe-delta 1
         --json "${WORK}/msckf_car_eval.json")
  json_get(want_t "${WORK}/msckf_car_eval.json" metrics frame_to_frame translation mean)
  json_get(want_ate "${WORK}/msckf_car_eval.json" metrics ate translation rmse)
  file(READ "${out}/report.json" report)
  string(JSON n LENGTH "${report}" runs)
  math(EXPR last "${n} - 1")
  set(checked 0)
  foreach(i RANGE ${last})
    string(JSON ds GET "${report}" runs ${i} dataset)
    string(JSON est GET "${report}" runs ${i} estimator)
    string(JSON cond GET "${report}" runs ${i} condition)
    string(JSON status GET "${report}" runs ${i} status)
    if(est STREQUAL "msckf" AND cond STREQUAL "normal" AND ds STREQUAL "car")
      string(JSON t GET "${report}" runs ${i} paper_t_mae_m)
      string(JSON ate GET "${report}" runs ${i} ate_rmse_m)
      if(NOT status STREQUAL "ok")
        message(FATAL_ERROR "msckf on the clean car sequence: ${status}")
      endif()
      # Both read the same TUM file and evaluate it the same way: the very same doubles.
      if(NOT t STREQUAL want_t OR NOT ate STREQUAL want_ate)
        message(FATAL_ERROR "compare: per-frame t ${t} m, ATE ${ate} m; ssf run + ssf evaluate: ${want_t} m, ${want_ate} m")
      endif()
      set(checked 1)
    endif()
    if(have_neural EQUAL -1 AND est STREQUAL "neural-soft" AND NOT status STREQUAL "Fail")
      message(FATAL_ERROR "neural-soft is not built here and must be Fail, is ${status}")
    endif()
  endforeach()
  if(NOT checked)
    message(FATAL_ERROR "no msckf/normal/car run in report.json")
  endif()
  snapshot("${out}" first)
  file(WRITE "${WORK}/first_snapshot.txt" "${first}")

elseif(CASE STREQUAL "rerun")
  file(READ "${WORK}/first_snapshot.txt" first)
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${out}" --jobs 2)
  json_get(cached "${out}/timings.json" runs_cached)
  if(NOT cached EQUAL expected_runs)
    message(FATAL_ERROR "rerun: ${cached} of ${expected_runs} runs came from the cache")
  endif()
  snapshot("${out}" second)
  if(NOT first STREQUAL second)
    message(FATAL_ERROR "the cached rerun changed the report:\n${first}\nvs\n${second}")
  endif()
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${out}" --jobs 2 --fresh)
  json_get(cached "${out}/timings.json" runs_cached)
  if(NOT cached EQUAL 0)
    message(FATAL_ERROR "--fresh still used ${cached} cached runs")
  endif()
  snapshot("${out}" third)
  if(NOT first STREQUAL third)
    message(FATAL_ERROR "recomputing the experiment changed the report:\n${first}\nvs\n${third}")
  endif()

elseif(CASE STREQUAL "shard")
  # Two shards of a job array into one cache, then --report-only: the same report as the
  # unsharded first run, byte for byte.
  file(READ "${WORK}/first_snapshot.txt" first)
  set(sharded "${WORK}/sharded")
  file(REMOVE_RECURSE "${sharded}")
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${sharded}" --jobs 2 --shard 1/2)
  if(EXISTS "${sharded}/report.md" OR NOT EXISTS "${sharded}/shards/shard-1-of-2.json")
    message(FATAL_ERROR "a shard must record what it ran and write no report")
  endif()
  execute_process(COMMAND "${SSF}" compare "${EXPERIMENT}" --out "${sharded}" --report-only
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "--report-only.*runs are not in the cache")
    message(FATAL_ERROR "--report-only with a shard missing must exit 2 saying so (rc ${rc}):\n${err}")
  endif()
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${sharded}" --jobs 2 --shard 2/2)
  file(READ "${sharded}/shards/shard-1-of-2.json" one)
  file(READ "${sharded}/shards/shard-2-of-2.json" two)
  string(JSON ran_one LENGTH "${one}" ran)
  string(JSON ran_two LENGTH "${two}" ran)
  math(EXPR ran_both "${ran_one} + ${ran_two}")
  json_get(shared "${WORK}/quick/timings.json" runs_shared)
  math(EXPR distinct "${expected_runs} - ${shared}")
  if(NOT ran_both EQUAL distinct OR ran_one EQUAL 0 OR ran_two EQUAL 0)
    message(FATAL_ERROR "shards ran ${ran_one} + ${ran_two} runs; the grid has ${distinct} distinct runs")
  endif()
  run_ok("${SSF}" compare "${EXPERIMENT}" --out "${sharded}" --jobs 2 --report-only)
  json_get(cached "${sharded}/timings.json" runs_cached)
  if(NOT cached EQUAL expected_runs)
    message(FATAL_ERROR "--report-only ran something: ${cached} of ${expected_runs} runs from the cache")
  endif()
  snapshot("${sharded}" merged)
  if(NOT first STREQUAL merged)
    message(FATAL_ERROR "the sharded report differs from the unsharded one:\n${first}\nvs\n${merged}")
  endif()

elseif(CASE STREQUAL "bad_yaml")
  file(MAKE_DIRECTORY "${WORK}_bad")
  set(bad "${WORK}_bad/bad.yaml")
  file(WRITE "${bad}" "datasets:\n  - {name: car, profile: car}\nconditions: [normal, foggy]\nestimators: [msckf]\n")
  execute_process(COMMAND "${SSF}" compare "${bad}" --out "${WORK}_bad/out" RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "bad.yaml:3: field 'conditions\\[1\\]': unknown condition 'foggy'")
    message(FATAL_ERROR "a bad experiment must exit 2 naming file:line and key (rc ${rc}):\n${err}")
  endif()

elseif(CASE STREQUAL "screenshot")
  if(NOT CHROMIUM)
    message(STATUS "SKIPPED: chromium not found (tools/setup.sh installs it)")
    return()
  endif()
  set(png "${WORK}/report_screenshot.png")
  file(REMOVE "${png}")
  # As root Chromium needs --no-sandbox; a private profile keeps runs independent.
  # The virtual time budget lets the linked PNGs load before the shot.
  execute_process(COMMAND "${CHROMIUM}" --headless --no-sandbox --disable-gpu --hide-scrollbars
                          --user-data-dir=${WORK}/chromium-profile --screenshot=${png} --window-size=1280,2000
                          --virtual-time-budget=10000
                          "file://${out}/report.html"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
  if(NOT EXISTS "${png}")
    message(FATAL_ERROR "chromium wrote no screenshot (rc ${rc}):\n${o}\n${e}")
  endif()
  file(SIZE "${png}" bytes)
  file(READ "${png}" magic LIMIT 8 HEX)
  # A blank 1280x2000 page compresses to a few kB; the report's tables and plots give far more.
  if(NOT magic STREQUAL "89504e470d0a1a0a" OR bytes LESS 60000)
    message(FATAL_ERROR "screenshot ${png} is not a non-trivial PNG (${bytes} bytes, magic ${magic})")
  endif()
  file(READ "${out}/report.html" html)
  # Linked PNGs (figures/, machine/figures/); data URIs do not count. A ';' in a caption would
  # split a match in two list elements: count on a copy without them.
  string(REPLACE ";" "," html_no_semicolons "${html}")
  string(REGEX MATCHALL "<img [^>]*src=\"[^\"]+\\.png\"" imgs "${html_no_semicolons}")
  string(REGEX MATCHALL "<table" tables "${html_no_semicolons}")
  list(LENGTH imgs n_img)
  list(LENGTH tables n_tables)
  if(n_img LESS 7 OR n_tables LESS 6)
    message(FATAL_ERROR "report.html has ${n_img} linked images and ${n_tables} tables")
  endif()
  message(STATUS "screenshot ${png}: ${bytes} bytes; page has ${n_tables} tables, ${n_img} images")

  # A real browser loads every linked PNG: a copy of the page beside it (so figures/ resolves)
  # runs a script on load that writes what it found into the DOM, which Chromium dumps.
  set(script [=[<script>
window.onload = function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].complete && images[i].naturalWidth > 0) ++loaded;
  }
  var check = document.createElement('pre');
  check.id = 'ssf-browser-check';
  check.textContent = 'images=' + images.length + ' loaded=' + loaded +
                      ' headline=' + (document.getElementById('table-headline') ? 1 : 0);
  document.body.appendChild(check);
};
</script>
]=])
  string(FIND "${html}" "</body>" body_end)
  if(body_end EQUAL -1)
    message(FATAL_ERROR "report.html has no </body>")
  endif()
  set(check_page "${out}/report_browser_check.html")
  string(REPLACE "</body>" "${script}</body>" checked_html "${html}")
  file(WRITE "${check_page}" "${checked_html}")
  execute_process(COMMAND "${CHROMIUM}" --headless --no-sandbox --disable-gpu --user-data-dir=${WORK}/chromium-profile
                          --allow-file-access-from-files --virtual-time-budget=10000 --dump-dom "file://${check_page}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE dom ERROR_VARIABLE e TIMEOUT 120)
  set(result_pattern "<pre id=\"ssf-browser-check\">images=([0-9]+) loaded=([0-9]+) headline=([01])</pre>")
  string(REGEX MATCH "${result_pattern}" found "${dom}")
  if(NOT found)
    message(FATAL_ERROR "the browser check wrote no result (rc ${rc}):\n${e}")
  endif()
  set(n_seen ${CMAKE_MATCH_1})
  set(n_loaded ${CMAKE_MATCH_2})
  set(headline ${CMAKE_MATCH_3})
  message(STATUS "browser: ${found}")
  if(NOT n_loaded EQUAL n_seen OR n_seen LESS 7 OR NOT n_seen EQUAL n_img OR NOT headline EQUAL 1)
    message(FATAL_ERROR "in Chromium ${n_loaded} of ${n_seen} images loaded (want all, >= 7, ${n_img} in the page); "
                        "table-headline present: ${headline} (want 1)")
  endif()
  file(REMOVE "${check_page}")

else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
