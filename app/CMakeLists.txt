add_library(pmbc_app
  atomic_file.cpp
  csv.cpp
  cmd_speciate.cpp
  cmd_titrate.cpp
  cmd_replay.cpp
  cmd_run.cpp
  inputs_csv.cpp
  run_config.cpp
)
target_include_directories(pmbc_app PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pmbc_app PUBLIC pmbc_control pmbc_estimation pmbc_model CLI11::CLI11
                                      nlohmann_json::nlohmann_json)
target_compile_definitions(pmbc_app PUBLIC PMBC_VERSION="${PROJECT_VERSION}")

add_executable(pmbc main.cpp)
target_link_libraries(pmbc PRIVATE pmbc_app)
