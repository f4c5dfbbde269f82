# io: CSV reading and writing, files written whole or not at all, the input error, the
# version and the build's provenance. A leaf: it depends on nothing of pmbc.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/io/version.hpp @ONLY)

# The provenance (io/provenance.hpp): the code revision is taken at build time, not at
# configure time, by the target pmbc_revision, which runs cmake/revision.cmake on every
# build; the script rewrites build_info.cpp only when its text changes (HEAD moved, the
# dirty state changed), so otherwise nothing recompiles. It also runs now, so that the file
# exists before the first build.
find_package(Git QUIET)  # absent git: the revision is "unknown"
set(pmbc_build_info ${PROJECT_BINARY_DIR}/generated/io/build_info.cpp)
set(pmbc_revision_args
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp.in
  -DOUTPUT=${pmbc_build_info}
  -DGIT=${GIT_EXECUTABLE}
  "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
if(CMAKE_CONFIGURATION_TYPES)
  set(pmbc_config_build_type $<CONFIG>)
else()
  set(pmbc_config_build_type ${CMAKE_BUILD_TYPE})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} ${pmbc_revision_args} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(pmbc_revision
  COMMAND ${CMAKE_COMMAND} ${pmbc_revision_args} -DBUILD_TYPE=${pmbc_config_build_type}
    -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${pmbc_build_info}
  COMMENT "pmbc: the code revision (git describe --always --dirty)"
  VERBATIM)

pmbc_add_library(io
  atomic_file.cpp
  csv.cpp
  interrupt.cpp
  output_files.cpp
  paths.cpp
  provenance.cpp
  ${pmbc_build_info}
)
add_dependencies(pmbc_io pmbc_revision)
install(FILES ${PROJECT_BINARY_DIR}/generated/io/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pmbc/io)
