# The benchmark suite's Python parts (deploy/suite/): metrics against
# hand-computed cases, the scenario generator, the report of one scenario's
# episodes, and one instance of every
# family through sigmaplan-eval (every generated file loads and runs).
set(suite_dir ${PROJECT_SOURCE_DIR}/deploy/suite)
add_test(NAME suite_metrics COMMAND ${SIGMAPLAN_PYTHON3} ${suite_dir}/test_metrics.py)
add_test(NAME suite_families COMMAND ${SIGMAPLAN_PYTHON3} ${suite_dir}/test_families.py)
add_test(NAME suite_scenario_report
         COMMAND ${SIGMAPLAN_PYTHON3} ${suite_dir}/test_scenario_report.py)
# Then again with --reuse: every instance is read back, none run, and the
# report is the same but for its wall time.
add_test(NAME suite_smoke
  COMMAND bash -c "set -e; run() { \"$0\" \"$1\" --build \"$2\" --episodes 1 --variants ecut-aware,ecut-unaware --jobs 2 --out \"$3\" \"\${@:4}\" > /dev/null; }; run \"$@\"; cp \"$3/report.md\" \"$3/first.md\"; run \"$@\" --reuse; grep -q ' (12 instances read from an earlier run)' \"$3/report.md\"; diff <(grep -v '^Wall time' \"$3/first.md\") <(grep -v '^Wall time' \"$3/report.md\")"
          ${SIGMAPLAN_PYTHON3} ${suite_dir}/run_suite.py ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(suite_metrics suite_families suite_scenario_report PROPERTIES LABELS suite TIMEOUT 60)
set_tests_properties(suite_smoke PROPERTIES LABELS suite TIMEOUT 300 PROCESSORS 2)
# The committed hospital scenario is what its generator writes.
add_test(NAME hospital_scenario_generated
  COMMAND bash -c "diff <(\"$0\" \"$1\") \"$2\""
          ${SIGMAPLAN_PYTHON3} ${PROJECT_SOURCE_DIR}/deploy/config/hospital/make_scenario.py
          ${PROJECT_SOURCE_DIR}/deploy/config/hospital.pbtxt)
add_test(NAME hospital_robot2_scenario_generated
  COMMAND bash -c "diff <(\"$0\" \"$1\" --name hospital_robot2 --robot robot2 --theta 3.1416 --goal 0 2.2) \"$2\""
          ${SIGMAPLAN_PYTHON3} ${PROJECT_SOURCE_DIR}/deploy/config/hospital/make_scenario.py
          ${PROJECT_SOURCE_DIR}/deploy/config/hospital_robot2.pbtxt)
set_tests_properties(hospital_scenario_generated hospital_robot2_scenario_generated
                     PROPERTIES LABELS suite TIMEOUT 60)
