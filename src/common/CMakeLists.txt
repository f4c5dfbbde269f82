# common: the header-only vocabulary every library of src/ may use (name_table.hpp).
pmbc_add_library(common INTERFACE)
