# cmake -P revision_script_test.cmake: cmake/revision.cmake, the build-time revision, in a
# scratch folder: "unknown" in a tree without .git (a tarball), and in one unpacked inside
# another repository; a commit's hash in a git checkout and "-dirty" once a tracked file
# changes; the generated file rewritten only when its text changes (its time stamp kept).
#   -DSCRIPT=cmake/revision.cmake -DTEMPLATE=src/io/build_info.cpp.in -DWORK=DIR -DGIT=git
foreach(var SCRIPT TEMPLATE WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "revision_script_test.cmake: -D${var}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/tarball)
set(out ${WORK}/build_info.cpp)

function(write_revision source)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${source} -DTEMPLATE=${TEMPLATE}
      -DOUTPUT=${out} -DGIT=${GIT} -DBUILD_TYPE=Release "-DCOMPILER=GNU 12.2.0" -P ${SCRIPT}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "revision.cmake failed for ${source}: ${o}${e}")
  endif()
endfunction()

function(expect_revision pattern what)
  file(READ ${out} text)
  if(NOT text MATCHES "Revision\\(\\) { return \"(${pattern})\"; }")
    message(FATAL_ERROR "${what}: the revision is not ${pattern}:\n${text}")
  endif()
  if(NOT text MATCHES "BuildType\\(\\) { return \"Release\"; }" OR
     NOT text MATCHES "Compiler\\(\\) { return \"GNU 12.2.0\"; }")
    message(FATAL_ERROR "${what}: build type or compiler missing:\n${text}")
  endif()
endfunction()

# A tree without .git: unknown.
write_revision(${WORK}/tarball)
expect_revision("unknown" "a tree without .git")

# Unchanged text: the file is left alone (no recompilation).
file(TIMESTAMP ${out} before "%s")
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
write_revision(${WORK}/tarball)
file(TIMESTAMP ${out} after "%s")
if(NOT before STREQUAL after)
  message(FATAL_ERROR "revision.cmake rewrote an unchanged ${out} (${before} -> ${after})")
endif()

if(NOT GIT)
  message(STATUS "git not found: the checkout cases are skipped")
  return()
endif()

# A git checkout: its abbreviated hash, then -dirty.
set(repo ${WORK}/repo)
file(MAKE_DIRECTORY ${repo})
file(WRITE ${repo}/a.txt "one\n")
foreach(cmd "init -q" "add a.txt" "-c user.name=t -c user.email=t@t commit -q -m one")
  separate_arguments(args UNIX_COMMAND "${cmd}")
  execute_process(COMMAND ${GIT} -C ${repo} ${args} RESULT_VARIABLE rc ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "git ${cmd}: ${e}")
  endif()
endforeach()
execute_process(COMMAND ${GIT} -C ${repo} rev-parse --short HEAD
  OUTPUT_VARIABLE hash OUTPUT_STRIP_TRAILING_WHITESPACE)
write_revision(${repo})
expect_revision("${hash}" "a clean checkout")
file(WRITE ${repo}/a.txt "two\n")
write_revision(${repo})
expect_revision("${hash}-dirty" "a checkout with a changed file")

# A tarball unpacked inside a checkout: not the checkout's revision.
file(MAKE_DIRECTORY ${repo}/unpacked)
write_revision(${repo}/unpacked)
expect_revision("unknown" "a tree without .git inside a checkout")
message(STATUS "revision.cmake: unknown without .git, ${hash} and ${hash}-dirty in a checkout")
