include(GoogleTest)

# One test executable per folder of src/ (and app/), mirroring the source tree.
function(pmbc_add_test_dir name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE pmbc_app GTest::gtest_main)
  target_compile_definitions(${name}_tests PRIVATE
    PMBC_EXE="$<TARGET_FILE:pmbc>"
    PMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name}_tests pmbc)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

pmbc_add_test_dir(model)
pmbc_add_test_dir(estimation)
pmbc_add_test_dir(control)
pmbc_add_test_dir(app)

# The MPI runner's tests (label "mpi"; make test-mpi): pmbc-mpi under mpirun against pmbc.
if(PMBC_MPI)
  add_executable(mpi_tests mpi/mpi_batch_test.cpp)
  target_include_directories(mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)  # cli_test_util.hpp
  target_link_libraries(mpi_tests PRIVATE pmbc_app GTest::gtest_main)
  target_compile_definitions(mpi_tests PRIVATE
    PMBC_EXE="$<TARGET_FILE:pmbc>"
    PMBC_MPI_EXE="$<TARGET_FILE:pmbc-mpi>"
    PMBC_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    PMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(mpi_tests pmbc pmbc-mpi)
  # Serial: each test starts up to 3 ranks on the 2 cores, and one kills runs mid-way.
  gtest_discover_tests(mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS mpi RUN_SERIAL TRUE)
endif()
