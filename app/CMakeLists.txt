add_library(pmbc_app
  atomic_file.cpp
  cli_error.cpp
  csv.cpp
  cmd_speciate.cpp
  cmd_titrate.cpp
  cmd_plot.cpp
  cmd_run.cpp
  cmd_scenario_keys.cpp
  cmd_replay.cpp
  cmd_estimate.cpp
  cmd_estimator_study.cpp
  estimation_io.cpp
  inputs_csv.cpp
  batch_runner.cpp
  batch_command.cpp
  cmd_batch.cpp
  cmd_reproduce.cpp
  cmd_report.cpp
  golden.cpp
  measures.cpp
  progress.cpp
  report.cpp
  results_db.cpp
  stats.cpp
  study.cpp
  reproduction.cpp
  reproduction_page.cpp
  thesis_values.cpp
  run_config.cpp
  scenario.cpp
)
target_include_directories(pmbc_app PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pmbc_app PUBLIC pmbc_control pmbc_estimation pmbc_model CLI11::CLI11
                                      nlohmann_json::nlohmann_json
                                      tomlplusplus::tomlplusplus SQLite::SQLite3 Threads::Threads)
target_compile_definitions(pmbc_app PUBLIC PMBC_VERSION="${PROJECT_VERSION}"
  PMBC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/pmbc_plot.py")

add_executable(pmbc main.cpp)
target_link_libraries(pmbc PRIVATE pmbc_app)

# The MPI runner of `pmbc batch` (docs/batch.md): a separate executable, so that pmbc itself
# needs no MPI.
if(PMBC_MPI)
  add_executable(pmbc-mpi batch_mpi.cpp)
  target_link_libraries(pmbc-mpi PRIVATE pmbc_app MPI::MPI_CXX)
endif()
