// Content search in `motion serve` (serve_api.h, docs/viewer.md): GET /api/search
// (motion_search: where a joint goes) and GET /api/nearest (motion_nearest: the
// nearest poses). Every value from the request is checked, then bound as an SQL
// parameter; the SQL text is made of fixed pieces only.
#include <nlohmann/json.hpp>
#include <vector>

#include "serve_api.h"
#include "serve_params.h"

namespace motion::cli {

using nlohmann::json;

namespace {

// A failed statement of SQL function `fn`: a 400 when the function's message names one
// of the arguments the request gave (`fn: joint...`), else a 500 (the library's fault,
// for example a damaged index).
ApiResponse sql_failure(sqlite3* db, const std::string& fn, const std::vector<std::string>& args) {
  const std::string message = db_message(db);
  for (const std::string& a : args) {
    const std::string prefix = fn + ": " + a;
    if (message.compare(0, prefix.size(), prefix) == 0 && message.size() > prefix.size() &&
        (message[prefix.size()] == ':' || message[prefix.size()] == ' '))
      return api_error(400, message);
  }
  return api_error(500, message);
}

void bind_text(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

// One inclusive bound of a search: the column, its operator and the value.
struct Bound {
  const char* condition;  // " AND x >= ?"
  double value;
};

// The bounds the request gives on x, y, z (x0..x1 and so on) and on frame (frame0..frame1).
bool search_bounds(const ApiParams& p, std::vector<Bound>* out, ApiResponse* error) {
  static const char* const kAxes[][4] = {{"x0", "x1", " AND x >= ?", " AND x <= ?"},
                                         {"y0", "y1", " AND y >= ?", " AND y <= ?"},
                                         {"z0", "z1", " AND z >= ?", " AND z <= ?"}};
  for (const auto& a : kAxes) {
    double lo = 0;
    double hi = 0;
    bool has_lo = false;
    bool has_hi = false;
    if (!number_param(p, a[0], &lo, &has_lo, error) || !number_param(p, a[1], &hi, &has_hi, error)) return false;
    if (has_lo && has_hi && lo > hi) {
      *error = api_error(400, std::string(a[0]) + " must be at most " + a[1]);
      return false;
    }
    if (has_lo) out->push_back({a[2], lo});
    if (has_hi) out->push_back({a[3], hi});
  }
  constexpr long kMaxFrame = 0x7FFFFFFF;
  long f0 = 0;
  long f1 = 0;
  if (!int_param(p, "frame0", 0, kMaxFrame, 0, &f0, error) ||
      !int_param(p, "frame1", f0, kMaxFrame, kMaxFrame, &f1, error))
    return false;
  if (p.count("frame0")) out->push_back({" AND frame >= ?", static_cast<double>(f0)});
  if (p.count("frame1")) out->push_back({" AND frame <= ?", static_cast<double>(f1)});
  return true;
}

}  // namespace

ApiResponse LibraryApi::search(const ApiParams& p) {
  ApiResponse error;
  Library* lib = nullptr;
  std::string joint;
  long limit = 0;
  std::vector<Bound> bounds;
  if (!source(p, "self", &lib, &error) || !text_param(p, "joint", &joint, &error) ||
      !int_param(p, "limit", 1, kMaxSearchRows, kDefaultSearchRows, &limit, &error) ||
      !search_bounds(p, &bounds, &error))
    return error;
  auto clip = p.find("name");
  if (clip != p.end() && clip->second.empty()) return api_error(400, "name must not be empty");
  std::lock_guard<std::mutex> lock(mutex_);
  // A library made before the spatial index answers motion_search by decoding every clip
  // (docs/library.md): too slow to run under the server's lock, so it is refused.
  StatusOr<Statement> indexed = lib->db->prepare("SELECT count(*) FROM sqlite_schema WHERE name = ?1");
  if (!indexed.ok()) return api_error(500, indexed.status().message());
  const std::string bbox = table_ + "_bbox";
  bind_text(indexed->get(), 1, bbox);
  if (sqlite3_step(indexed->get()) != SQLITE_ROW || sqlite3_column_int(indexed->get(), 0) == 0) {
    return api_error(409,
                     "the library has no spatial index (it was made before it), so a search would decode "
                     "every clip; INSERT INTO " +
                         table_ + "(" + table_ + ") VALUES('rebuild') makes it");
  }
  std::string sql = "SELECT name, frame, x, y, z FROM motion_search(?1, ?2) WHERE 1";
  int n = 2;
  for (const Bound& b : bounds) sql += b.condition + std::to_string(++n);
  if (clip != p.end()) sql += " AND name = ?" + std::to_string(++n);
  sql += " LIMIT ?" + std::to_string(++n);  // one row more than the limit: whether there are more
  StatusOr<Statement> s = lib->db->prepare(sql);
  if (!s.ok()) return api_error(500, s.status().message());
  sqlite3_stmt* st = s->get();
  bind_text(st, 1, table_);
  if (joint_is_index(joint)) sqlite3_bind_int64(st, 2, std::stoll(joint));
  else bind_text(st, 2, joint);
  n = 2;
  for (const Bound& b : bounds) sqlite3_bind_double(st, ++n, b.value);
  if (clip != p.end()) bind_text(st, ++n, clip->second);
  sqlite3_bind_int64(st, ++n, limit + 1);
  json rows = json::array();
  bool more = false;
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    if (static_cast<long>(rows.size()) == limit) {
      more = true;
      continue;
    }
    rows.push_back(json{{"name", column_text(st, 0)},
                        {"frame", sqlite3_column_int64(st, 1)},
                        {"x", sqlite3_column_double(st, 2)},
                        {"y", sqlite3_column_double(st, 3)},
                        {"z", sqlite3_column_double(st, 4)}});
  }
  if (rc != SQLITE_DONE) return sql_failure(lib->db->handle(), "motion_search", {"joint"});
  return json_response(json{{"joint", joint}, {"limit", limit}, {"truncated", more}, {"rows", rows}});
}

ApiResponse LibraryApi::nearest(const ApiParams& p) {
  ApiResponse error;
  Library* lib = nullptr;
  std::string name;
  long k = 0;
  if (!source(p, "self", &lib, &error) || !text_param(p, "name", &name, &error) ||
      !int_param(p, "k", 1, kMaxNearestK, 10, &k, &error))
    return error;
  if (!p.count("frame")) return api_error(400, "frame is required");
  auto ex = p.find("exclude");
  long window = -1;
  if (ex != p.end() && ex->second != "clip" && !int_param(p, "exclude", 0, kMaxExcludeWindow, 0, &window, &error))
    return api_error(400, "exclude must be 'clip' or a frame window 0.." + std::to_string(kMaxExcludeWindow));
  std::lock_guard<std::mutex> lock(mutex_);
  int frames = 0;
  long frame = 0;
  if (!frame_count(*lib, name, &frames, &error) || !int_param(p, "frame", 0, frames - 1, 0, &frame, &error))
    return error;
  StatusOr<Statement> s =
      lib->db->prepare("SELECT name, frame, distance FROM motion_nearest(?1, ?2, ?3, ?4, ?5) ORDER BY distance");
  if (!s.ok()) return api_error(500, s.status().message());
  sqlite3_stmt* st = s->get();
  bind_text(st, 1, table_);
  bind_text(st, 2, name);
  sqlite3_bind_int64(st, 3, frame);
  sqlite3_bind_int64(st, 4, k);
  if (window >= 0) sqlite3_bind_int64(st, 5, window);
  else if (ex != p.end()) bind_text(st, 5, "clip");
  json rows = json::array();
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    rows.push_back(json{{"name", column_text(st, 0)},
                        {"frame", sqlite3_column_int64(st, 1)},
                        {"distance", sqlite3_column_double(st, 2)}});
  if (rc != SQLITE_DONE) return sql_failure(lib->db->handle(), "motion_nearest", {"clip", "frame", "k", "exclude"});
  json exclude = window >= 0 ? json(window) : ex != p.end() ? json("clip") : json(nullptr);
  return json_response(json{{"name", name}, {"frame", frame}, {"k", k}, {"exclude", exclude}, {"rows", rows}});
}

}  // namespace motion::cli
