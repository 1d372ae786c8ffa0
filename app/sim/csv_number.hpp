#pragma once
// One number of a CSV row, as the run's outputs write them.

#include <charconv>
#include <string>

namespace nsq::app {

/// Appends "," and `value` as printf's "%.9g" would write it (C locale), without printf's cost:
/// fixed-format numbers, so that reruns give identical bytes.
inline void append_csv_number(std::string& row, double value) {
  char text[32] = {','};
  const std::to_chars_result end =
      std::to_chars(text + 1, text + sizeof text, value, std::chars_format::general, 9);
  row.append(text, end.ptr);
}

}  // namespace nsq::app
