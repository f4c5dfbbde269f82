# The installed package (label "install"): installs this build tree into a prefix under the
# build directory, builds examples/consumer against it with this build's compiler, build type
# and flags, runs it, and checks its IAE against the installed `pmbc run`'s (install_test.cmake).
# It installs what the build has built: run it after a build of the libraries and pmbc.
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONFIG=$<CONFIG>
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DDEPS_PREFIX_PATH=${CMAKE_PREFIX_PATH}"
    -DPACKAGE_VERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 300)
