cmake_minimum_required(VERSION 3.25)
project(pmbc VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the benchmarks and the closed loops want optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are errors in CI's builds (CI=true in the environment), and on request.
if("$ENV{CI}" STREQUAL "true")
  set(pmbc_werror_default ON)
else()
  set(pmbc_werror_default OFF)
endif()
option(PMBC_WERROR "Treat compiler warnings as errors" ${pmbc_werror_default})
option(PMBC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PMBC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PMBC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PMBC_FUZZ "Build the libFuzzer targets (clang only; see `make fuzz`)" OFF)
option(PMBC_MPI "Build pmbc-mpi, the batch runner over MPI ranks (scripts/install-deps.sh --mpi; make test-mpi)" OFF)
set(PMBC_PYTHON AUTO CACHE STRING
    "The Python module pmbc (docs/python.md): AUTO when pybind11 and numpy are found, ON, OFF; off with PMBC_SANITIZE")
set_property(CACHE PMBC_PYTHON PROPERTY STRINGS AUTO ON OFF)

# Byte-identical output within one build: no fused multiply-add contraction,
# no fast-math, no -march=native.
# -fno-math-errno changes no result (libm calls only stop setting errno).
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
if(PMBC_WERROR)
  add_compile_options(-Werror)
endif()
# The sanitizer flags are named once: src/CMakeLists.txt also puts them on the installed
# libraries' interface, so that a program built against a sanitized pmbc links.
set(PMBC_SANITIZE_COMPILE_OPTIONS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
set(PMBC_SANITIZE_LINK_OPTIONS -fsanitize=address,undefined)
if(PMBC_SANITIZE)
  add_compile_options(${PMBC_SANITIZE_COMPILE_OPTIONS})
  add_link_options(${PMBC_SANITIZE_LINK_OPTIONS})
endif()

find_package(SUNDIALS 6.4 REQUIRED COMPONENTS ida nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
if(PMBC_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

include(GNUInstallDirs)
add_subdirectory(src)
add_subdirectory(app)
# A sanitizer-built extension cannot load into the interpreter: no module with PMBC_SANITIZE.
if(PMBC_PYTHON AND NOT PMBC_SANITIZE)
  add_subdirectory(python)
endif()

if(PMBC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PMBC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PMBC_FUZZ needs clang: configure with CXX=clang++ (make fuzz does)")
  endif()
  add_subdirectory(tests/fuzz)
endif()
if(PMBC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
