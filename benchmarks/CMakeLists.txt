file(GLOB bm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bm_*.cpp)
foreach(src ${bm_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pmbc_control benchmark::benchmark)
endforeach()

# Accuracy studies: separate executables that print CSV (no timing).
file(GLOB accuracy_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_*.cpp)
foreach(src ${accuracy_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pmbc_control)
endforeach()
# The paired closed loops build their runs as `pmbc run` does (scenario/scenario.hpp) and use
# batch/stats.hpp for the intervals; both studies write their CSV with io/atomic_file.hpp.
target_link_libraries(accuracy_paired_engines PRIVATE pmbc_batch)
target_link_libraries(accuracy_work_precision PRIVATE pmbc_control pmbc_io)

# bm_batch times the batch's pieces (batch/runner.hpp, batch/results_db.hpp): it needs pmbc_batch.
target_link_libraries(bm_batch PRIVATE pmbc_batch)
target_compile_definitions(bm_batch PRIVATE PMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
