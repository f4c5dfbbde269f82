# batch: studies (seeds x settings), running their cases on threads, the results db, the
# report, the golden comparison and the statistics.
pmbc_add_library(batch
  golden.cpp
  report.cpp
  results_db.cpp
  resume.cpp
  runner.cpp
  stats.cpp
  study.cpp
  study_seeds.cpp
  study_settings.cpp
)
target_link_libraries(pmbc_batch PUBLIC pmbc_scenario
                                 PRIVATE tomlplusplus::tomlplusplus SQLite::SQLite3 Threads::Threads)
