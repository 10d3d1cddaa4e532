#include "ResultTable.h"

#include <cmath>
#include <stdexcept>

#include "NumberText.h"

namespace sgf {

std::size_t ResultTable::column(const std::string& c) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == c) return i;
  throw std::out_of_range("table " + name + " has no column " + c);
}

std::string toCsv(const ResultTable& t) {
  std::string out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (c) out += ',';
    out += t.columns[c];
  }
  out += "\n";
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ',';
      out += std::isnan(row[c]) ? "nan" : significant(row[c], 10);
    }
    out += "\n";
  }
  return out;
}

}  // namespace sgf
