# io: CSV reading and writing, files written whole or not at all, the input error, the
# version. A leaf: it depends on nothing of pmbc.
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/io/version.hpp @ONLY)
pmbc_add_library(io
  atomic_file.cpp
  csv.cpp
  interrupt.cpp
  output_files.cpp
  paths.cpp
)
install(FILES ${PROJECT_BINARY_DIR}/generated/io/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pmbc/io)
