#include "query_output.h"

#include <algorithm>
#include <charconv>
#include <vector>

#include "motion/json_writer.h"

namespace motion::cli {
namespace {

struct Cell {
  std::string text;
  bool number = false;
};

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

Status print_rows(const SqlRows& result, bool json) {
  const std::size_t columns = result.columns.size();
  std::vector<std::vector<Cell>> rows;
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (const cluster::Row& r : result.rows) {
    std::vector<Cell> row;
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < columns && c < r.size(); ++c) {
      const std::string& name = result.columns[c];
      const SqlValue& v = r[c];
      switch (v.type) {
        case SqlValue::Type::kInteger:
          row.push_back({std::to_string(v.integer), true});
          object[name] = v.integer;
          break;
        case SqlValue::Type::kFloat:
          row.push_back({number_text(v.real), true});
          object[name] = v.real;
          break;
        case SqlValue::Type::kNull:
          row.push_back({"NULL", false});
          object[name] = nullptr;
          break;
        default:
          row.push_back({v.bytes, false});
          object[name] = v.bytes;
          break;
      }
    }
    if (json) {
      array.push_back(std::move(object));
    } else {
      rows.push_back(std::move(row));
    }
  }
  if (json) return write_stdout(json_text(array) + "\n");
  std::vector<std::size_t> width(columns);
  for (std::size_t c = 0; c < columns; ++c) width[c] = result.columns[c].size();
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].text.size());
  }
  auto line = [&](const std::vector<Cell>& row) {
    std::string out;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].text.size(), ' ');
      if (c > 0) out += "  ";
      out += row[c].number ? pad + row[c].text : row[c].text + (c + 1 < row.size() ? pad : "");
    }
    return out + "\n";
  };
  std::vector<Cell> header;
  for (std::size_t c = 0; c < columns; ++c)
    header.push_back({result.columns[c], c > 0 && !rows.empty() && c < rows[0].size() && rows[0][c].number});
  std::string out = line(header);
  for (const auto& row : rows) out += line(row);
  return write_stdout(out);
}

}  // namespace motion::cli
