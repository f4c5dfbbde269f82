add_library(pmbc_estimation
  estimator_thesis.cpp
  fictitious_acid.cpp
)
target_include_directories(pmbc_estimation PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pmbc_estimation PUBLIC pmbc_model)
