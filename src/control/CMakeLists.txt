pmbc_add_library(control
  closed_loop.cpp
  pi.cpp
  supervisor.cpp
)
target_link_libraries(pmbc_control PUBLIC pmbc_estimation pmbc_model)
