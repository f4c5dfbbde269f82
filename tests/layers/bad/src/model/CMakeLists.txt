pmbc_add_library(model engine.cpp)
target_link_libraries(pmbc_model PUBLIC pmbc_control Eigen3::Eigen)
