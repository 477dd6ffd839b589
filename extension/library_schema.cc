#include "library_schema.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <utility>

#include "library_boxes.h"
#include "library_models.h"
#include "library_poses.h"
#include "motion/encode_options_json.h"

namespace motion::sql::library {
namespace {

constexpr const char* kHiddenNames[] = {"motion",   "clip",  "bvh",    "trajectory", "level", "from_frame",
                                        "to_frame", "joint", "frames", "frame_time", "codec", "mode",
                                        "levels",   "bytes", "hash",   "layer"};
static_assert(sizeof(kHiddenNames) / sizeof(kHiddenNames[0]) == static_cast<std::size_t>(Hidden::kCount));

constexpr const char* kHiddenTypes[] = {"BLOB",    "BLOB", "TEXT", "TEXT", "INTEGER", "INTEGER", "INTEGER", "ANY",
                                        "INTEGER", "REAL", "TEXT", "TEXT", "INTEGER", "INTEGER", "INTEGER", "INTEGER"};

std::string trim(const std::string& s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

Status bad_argument(const std::string& arg, const std::string& what) {
  return Status(ErrorCode::kInvalidArgument, "motion_library argument '" + arg + "': " + what);
}

// Splits "name rest": the name may be quoted with "", `` or [].
Status split_column(const std::string& arg, std::string* name, std::string* rest) {
  std::size_t end = 0;
  if (arg[0] == '"' || arg[0] == '`' || arg[0] == '[') {
    const char close = arg[0] == '[' ? ']' : arg[0];
    std::size_t i = 1;
    for (; i < arg.size(); ++i) {
      if (arg[i] != close) {
        *name += arg[i];
      } else if (close != ']' && i + 1 < arg.size() && arg[i + 1] == close) {
        *name += close;
        ++i;
      } else {
        break;
      }
    }
    if (i >= arg.size()) return bad_argument(arg, "unterminated quoted column name");
    end = i + 1;
  } else {
    while (end < arg.size() && is_identifier_char(arg[end])) ++end;
    *name = arg.substr(0, end);
  }
  if (name->empty()) return bad_argument(arg, "expected a column name or key=value");
  *rest = trim(arg.substr(end));
  return Status();
}

// The character that starts at s[i], whole: a multi-byte UTF-8 character with
// its continuation bytes (one byte of it would make the message invalid UTF-8).
std::string character_at(const std::string& s, std::size_t i) {
  std::size_t n = 1;
  while (n < 4 && i + n < s.size() && (static_cast<unsigned char>(s[i + n]) & 0xC0) == 0x80) ++n;
  return s.substr(i, n);
}

// A type is words and an optional (n) or (n, m): no constraints.
Status check_type(const std::string& arg, const std::string& type) {
  static const std::set<std::string> kConstraintWords = {"not",        "null",       "default", "primary",   "unique",
                                                         "check",      "references", "collate", "generated", "hidden",
                                                         "constraint", "as",         "key",     "on"};
  std::string word;
  for (std::size_t i = 0; i <= type.size(); ++i) {
    const char c = i < type.size() ? type[i] : ' ';
    if (is_identifier_char(c)) {
      word += c;
      continue;
    }
    if (!word.empty() && kConstraintWords.count(lower(word))) {
      return bad_argument(arg, "a column takes a name and a type only, not '" + word + "'");
    }
    word.clear();
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '(' && c != ')' && c != ',' && c != '+' && c != '-' &&
        c != '.') {
      return bad_argument(arg, "unexpected character '" + character_at(type, i) + "' in the column type");
    }
  }
  return Status();
}

Status apply_option(const std::string& arg, const std::string& key, std::string value, TableSpec* spec) {
  if (key != "options") return bad_argument(arg, "unknown option '" + key + "' (options='{...}')");
  if (value.size() >= 2 && value.front() == '\'' && value.back() == '\'') {
    std::string unquoted;
    for (std::size_t i = 1; i + 1 < value.size(); ++i) {
      unquoted += value[i];
      if (value[i] == '\'' && value[i + 1] == '\'') ++i;
    }
    value = unquoted;
  }
  StatusOr<EncodeOptions> o = parse_encode_options_json(value);
  if (!o.ok()) return bad_argument(arg, o.status().message());
  spec->options = std::move(o).value();
  return Status();
}

}  // namespace

const char* hidden_column_name(Hidden h) { return kHiddenNames[static_cast<int>(h)]; }

StatusOr<TableSpec> parse_table_arguments(const std::vector<std::string>& args) {
  TableSpec spec;
  std::set<std::string> seen = {"name", "rowid", "oid", "_rowid_"};
  for (const char* h : kHiddenNames) seen.insert(h);
  bool name_declared = false;
  bool options_given = false;
  for (const std::string& raw : args) {
    const std::string arg = trim(raw);
    if (arg.empty()) return bad_argument(raw, "empty argument");
    const std::size_t eq = arg.find('=');
    if (eq != std::string::npos && std::all_of(arg.begin(), arg.begin() + static_cast<std::ptrdiff_t>(eq),
                                               [](char c) { return is_identifier_char(c) || c == ' '; })) {
      const std::string key = lower(trim(arg.substr(0, eq)));
      if (key == "options" && options_given) return bad_argument(arg, "options= is given twice");
      MOTION_RETURN_IF_ERROR(apply_option(arg, key, trim(arg.substr(eq + 1)), &spec));
      options_given = true;
      continue;
    }
    UserColumn col;
    MOTION_RETURN_IF_ERROR(split_column(arg, &col.name, &col.type));
    MOTION_RETURN_IF_ERROR(check_type(arg, col.type));
    const std::string key = lower(col.name);
    if (key == "name" && !name_declared) {
      // The clip's name, which every table has: TEXT, whatever type is written.
      if (!col.type.empty() && lower(col.type) != "text") {
        return bad_argument(arg,
                            "the column 'name' is the clip's name, always TEXT (declare it as 'name' or "
                            "'name TEXT'; a column of another type needs another name)");
      }
      name_declared = true;
      continue;
    }
    if (seen.count(key)) return bad_argument(arg, "column name '" + col.name + "' is taken (docs/library.md)");
    seen.insert(key);
    spec.columns.push_back(col);
  }
  return spec;
}

std::string quote_identifier(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string shadow_table(const std::string& schema, const std::string& table, const char* suffix) {
  return quote_identifier(schema) + "." + quote_identifier(table + "_" + suffix);
}

bool has_command_column(const TableSpec& spec, const std::string& table) {
  for (const UserColumn& c : spec.columns) {
    if (lower(c.name) == lower(table)) return false;
  }
  for (const char* h : kHiddenNames) {
    if (lower(table) == h) return false;
  }
  return lower(table) != "name";
}

std::string declare_vtab_sql(const TableSpec& spec, const std::string& table) {
  std::string sql = "CREATE TABLE x(name TEXT";
  for (const UserColumn& c : spec.columns)
    sql += ", " + quote_identifier(c.name) + (c.type.empty() ? "" : " " + c.type);
  for (int i = 0; i < static_cast<int>(Hidden::kCount); ++i) {
    sql += std::string(", ") + kHiddenNames[i] + " " + kHiddenTypes[i] + " HIDDEN";
  }
  if (has_command_column(spec, table)) sql += ", " + quote_identifier(table) + " TEXT HIDDEN";
  return sql + ")";
}

std::string create_shadow_tables_sql(const std::string& schema, const std::string& table, const TableSpec& spec) {
  std::string sql =
      "CREATE TABLE " + shadow_table(schema, table, "clip") +
      "(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, hash INTEGER NOT NULL, frames INTEGER NOT NULL, "
      "frame_time REAL NOT NULL, codec TEXT NOT NULL, mode TEXT NOT NULL, levels INTEGER NOT NULL, "
      "bytes INTEGER NOT NULL, digest BLOB NOT NULL";
  for (std::size_t i = 0; i < spec.columns.size(); ++i) {
    sql += ", c" + std::to_string(i) + (spec.columns[i].type.empty() ? "" : " " + spec.columns[i].type);
  }
  sql += ", UNIQUE(hash, id));";
  sql += "CREATE TABLE " + shadow_table(schema, table, "chunk") + "(id INTEGER PRIMARY KEY, data BLOB NOT NULL);";
  sql += create_model_table_sql(schema, table);
  return sql + create_box_tables_sql(schema, table) + create_pose_table_sql(schema, table);
}

bool is_shadow_suffix(const char* suffix) {
  const std::string s = suffix;
  return s == "clip" || s == "chunk" || s == "bbox" || s == "boxclip" || s == "skeleton" || s == "pose" || s == "model";
}

}  // namespace motion::sql::library
