# scenario: every setting of one closed-loop run (the key registry and the TOML reader), the
# run summary (JSON), the measures read from it, the run CSV and the recorded inputs, and the
# CSVs of `pmbc estimate` and `pmbc estimator-study`.
pmbc_add_library(scenario
  estimate_csv.cpp
  estimator_study_csv.cpp
  key_help.cpp
  measures.cpp
  recorded_inputs.cpp
  run_csv.cpp
  run_summary.cpp
  scenario.cpp
  key_builders.cpp
  scenario_keys.cpp
  scenario_keys_controller.cpp
  scenario_keys_plant.cpp
)
target_link_libraries(pmbc_scenario PUBLIC pmbc_control pmbc_io nlohmann_json::nlohmann_json
                                    PRIVATE tomlplusplus::tomlplusplus)
