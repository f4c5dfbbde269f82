// The thesis's numbers that `pmbc reproduce` compares with pmbc's, transcribed once from
// the OCR of W89 chapter 6 (SPEC 3), each with its source and the study cases it belongs
// to. docs/reproduction.md prints this table in full; a test checks it against SPEC 3.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pmbc::reproduction {

//! One printed figure of the thesis (or one cell of its tables).
struct ThesisValue {
  std::string id;       //!< "t6.4/none/+", "t6.5/137/0.6", "t6.6/row3", "s6.7/computed"
  std::string source;   //!< where it is printed: "Table 6.4", "6.5 (text)"
  std::string what;     //!< what it is, in words
  std::string printed;  //!< as the OCR prints it ("631.0,577.9,50^.1")
  //! The numbers [in the measure's unit]; NaN where the OCR lost a digit.
  std::vector<double> values;
  std::string study;  //!< the shipped study (studies/<study>.toml)
  //! Which cases: (coordinate, label) pairs; a label "a|b" takes either value.
  std::vector<std::pair<std::string, std::string>> select;
  std::int64_t seed = -1;  //!< the thesis's seed of the number (-1: not stated)
  std::string measure;     //!< the results db's measure it compares with
  int runs = 1;            //!< how many runs the number (or each number) stands for
};

//! Every transcribed number, in the thesis's order.
const std::vector<ThesisValue>& ThesisValues();

//! The value with `id`; throws std::out_of_range naming it when there is none.
const ThesisValue& FindThesisValue(const std::string& id);

}  // namespace pmbc::reproduction
