# reproduction: `pmbc reproduce`, the thesis's tables beside pmbc's (docs/reproduction.md).
pmbc_add_library(reproduction
  markdown.cpp
  page.cpp
  reproduction.cpp
  section_6_2.cpp
  section_6_4.cpp
  section_6_7.cpp
  section_6_8.cpp
  section_6_9.cpp
  section_appendix.cpp
  section_header.cpp
  section_left_out.cpp
  section_summary.cpp
  section_table_6_4.cpp
  section_table_6_5.cpp
  section_table_6_6.cpp
  sections.cpp
  thesis_values.cpp
  verdicts.cpp
)
target_link_libraries(pmbc_reproduction PUBLIC pmbc_batch PRIVATE tomlplusplus::tomlplusplus)
