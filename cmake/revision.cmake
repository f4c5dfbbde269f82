# cmake -P revision.cmake: writes the build's provenance source (src/io/build_info.cpp.in ->
# OUTPUT): the code revision (`git describe --always --dirty` of SOURCE_DIR, taken now, at
# build time), the build type and the compiler. The file is rewritten only when its text
# changes, so a build after HEAD moved or the dirty state changed recompiles that one file,
# and any other build recompiles nothing. The revision is "unknown" when SOURCE_DIR is not
# the top of a git checkout (a tarball, even one unpacked inside another repository) or git
# is absent. Run by the target pmbc_revision on every build (src/io/CMakeLists.txt), and
# once at configure time so that the file exists.
#   -DSOURCE_DIR=  the source tree          -DTEMPLATE=  src/io/build_info.cpp.in
#   -DOUTPUT=      the generated .cpp       -DGIT=       the git executable ("" = none)
#   -DBUILD_TYPE=  CMAKE_BUILD_TYPE or the configuration ($<CONFIG>)
#   -DCOMPILER=    "ID VERSION", e.g. "GNU 12.2.0"
foreach(var SOURCE_DIR TEMPLATE OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "revision.cmake: -D${var}= is required")
  endif()
endforeach()

set(PMBC_REVISION "unknown")
if(GIT AND EXISTS "${SOURCE_DIR}/.git")  # .git: a folder, or a file in a worktree
  execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
    OUTPUT_VARIABLE top RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  file(REAL_PATH "${SOURCE_DIR}" source_real)
  if(rc EQUAL 0)
    file(REAL_PATH "${top}" top)
  endif()
  if(rc EQUAL 0 AND top STREQUAL source_real)
    execute_process(COMMAND "${GIT}" -C "${SOURCE_DIR}" describe --always --dirty
      OUTPUT_VARIABLE described RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(rc EQUAL 0 AND described MATCHES "^[-+._/A-Za-z0-9]+$")
      set(PMBC_REVISION "${described}")
    endif()
  endif()
endif()

set(PMBC_BUILD_TYPE "${BUILD_TYPE}")
if(PMBC_BUILD_TYPE STREQUAL "")
  set(PMBC_BUILD_TYPE "none")  # single-config generator without CMAKE_BUILD_TYPE
endif()
set(PMBC_COMPILER "${COMPILER}")
if(PMBC_COMPILER MATCHES "^ *$")
  set(PMBC_COMPILER "unknown")
endif()
# configure_file leaves OUTPUT untouched (its time stamp too) when the text is unchanged.
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
