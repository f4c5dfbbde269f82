add_library(pmbc_control
  closed_loop.cpp
  pi.cpp
  supervisor.cpp
)
target_include_directories(pmbc_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pmbc_control PUBLIC pmbc_estimation pmbc_model)
