#include "query_output.h"

#include <algorithm>
#include <charconv>
#include <vector>

#include "library_db.h"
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

Status print_rows(sqlite3* db, sqlite3_stmt* s, bool json, const std::string& what) {
  const int columns = sqlite3_column_count(s);
  std::vector<std::vector<Cell>> rows;
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    std::vector<Cell> row;
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (int c = 0; c < columns; ++c) {
      const char* name = sqlite3_column_name(s, c);
      switch (sqlite3_column_type(s, c)) {
        case SQLITE_INTEGER:
          row.push_back({std::to_string(sqlite3_column_int64(s, c)), true});
          object[name] = sqlite3_column_int64(s, c);
          break;
        case SQLITE_FLOAT:
          row.push_back({number_text(sqlite3_column_double(s, c)), true});
          object[name] = sqlite3_column_double(s, c);
          break;
        case SQLITE_NULL:
          row.push_back({"NULL", false});
          object[name] = nullptr;
          break;
        default:
          row.push_back({column_text(s, c), false});
          object[name] = column_text(s, c);
          break;
      }
    }
    if (json) {
      array.push_back(std::move(object));
    } else {
      rows.push_back(std::move(row));
    }
  }
  if (rc != SQLITE_DONE) return Status(ErrorCode::kInvalidArgument, what + ": " + db_message(db));
  if (json) return write_stdout(json_text(array) + "\n");
  std::vector<std::size_t> width(static_cast<std::size_t>(columns));
  for (int c = 0; c < columns; ++c) width[static_cast<std::size_t>(c)] = std::string(sqlite3_column_name(s, c)).size();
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
  for (int c = 0; c < columns; ++c)
    header.push_back(
        {sqlite3_column_name(s, c), c > 0 && !rows.empty() && rows[0][static_cast<std::size_t>(c)].number});
  std::string out = line(header);
  for (const auto& row : rows) out += line(row);
  return write_stdout(out);
}

}  // namespace motion::cli
