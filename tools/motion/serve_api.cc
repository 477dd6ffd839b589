// The API of `motion serve` (serve_api.h).
#include "serve_api.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "filmstrip.h"
#include "motion/codec.h"
#include "serve_params.h"

namespace motion::cli {

using nlohmann::json;

// Header facts of one clip row.
struct LibraryApi::Facts {
  json row;  // name, frames, frame_time, codec, mode, levels, bytes and the user columns
  int frames = 0;
  int max_level = 0;
  bool progressive = false;  // FKBC, DWT: a preview is a copy of some of the chunks
  std::string hash;          // the clip's content hash: a thumbnail cache key
};

namespace {

const char* const kFactColumns[] = {"frames", "frame_time", "codec", "mode", "levels", "bytes"};

json column_json(sqlite3_stmt* s, int c) {
  switch (sqlite3_column_type(s, c)) {
    case SQLITE_INTEGER: return sqlite3_column_int64(s, c);
    case SQLITE_FLOAT: return sqlite3_column_double(s, c);
    case SQLITE_NULL: return nullptr;
    case SQLITE_BLOB: return "(" + std::to_string(sqlite3_column_bytes(s, c)) + " bytes)";
    default: return column_text(s, c);
  }
}

bool is_progressive(const std::string& codec) { return codec == "fkbc" || codec == "dwt"; }

// The highest wavelet level a clip can be read at, and the coarse preview level the page starts with.
int max_level(const std::string& codec, int levels, int frames) {
  if (is_progressive(codec)) return levels;
  int l = 0;
  while (l < 30 && (2 << l) <= frames) ++l;
  return l;
}

// The level the page starts from and the thumbnails are drawn from: 1/8 of the rate.
int preview_level(int max_level_value) { return max_level_value < 3 ? max_level_value : 3; }

}  // namespace

ApiResponse api_error(int status, const std::string& message) {
  ApiResponse r;
  r.status = status;
  r.body = json{{"error", message}}.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

StatusOr<LibraryApi::Library> LibraryApi::open_library(const std::string& path, const std::string& table) {
  StatusOr<std::unique_ptr<LibraryDb>> db = LibraryDb::open(path, false, true);
  if (!db.ok()) return db.status();
  Status s = (*db)->require_table(table);
  if (!s.ok()) return s;
  StatusOr<std::vector<std::string>> cols = (*db)->columns(table);
  if (!cols.ok()) return cols.status();
  Library lib;
  // The user columns: between name and the hidden motion column.
  for (std::size_t i = 1; i < cols->size() && (*cols)[i] != "motion"; ++i) lib.user_columns.push_back((*cols)[i]);
  lib.db = std::move(*db);
  const std::size_t slash = path.find_last_of('/');
  lib.label = slash == std::string::npos ? path : path.substr(slash + 1);
  return lib;
}

StatusOr<std::unique_ptr<LibraryApi>> LibraryApi::open(const std::string& db_path, const std::string& table,
                                                       const std::string& compare_path) {
  StatusOr<Library> self = open_library(db_path, table);
  if (!self.ok()) return self.status();
  Library compare;
  if (!compare_path.empty()) {
    StatusOr<Library> c = open_library(compare_path, table);
    if (!c.ok()) return c.status();
    compare = std::move(*c);
  }
  return std::unique_ptr<LibraryApi>(new LibraryApi(std::move(*self), std::move(compare), table));
}

bool LibraryApi::source(const ApiParams& p, const char* fallback, Library** out, ApiResponse* error) {
  auto it = p.find("source");
  const std::string s = it == p.end() ? fallback : it->second;
  if (s == "self") {
    *out = &self_;
    return true;
  }
  if (s == "compare" && compare_.db) {
    *out = &compare_;
    return true;
  }
  *error = api_error(
      400, s == "compare" ? "source=compare needs motion serve --compare DB" : "source must be self or compare");
  return false;
}

ApiResponse LibraryApi::clips(const ApiParams& p) {
  long limit = 0;
  ApiResponse error;
  Library* lib = nullptr;
  if (!source(p, "self", &lib, &error)) return error;
  const std::vector<std::string>& user_columns = lib->user_columns;
  if (!int_param(p, "limit", 1, kMaxClipList, kMaxClipList, &limit, &error)) return error;
  auto q = p.find("q");
  const std::string needle = q == p.end() ? "" : q->second;
  std::string sql = "SELECT name";
  for (const char* c : kFactColumns) sql += std::string(", ") + c;
  for (const std::string& c : user_columns) sql += ", " + sql_identifier(c);
  sql += " FROM " + sql_identifier(table_);
  if (!needle.empty()) {
    sql += " WHERE instr(lower(name), lower(?1)) > 0";
    for (const std::string& c : user_columns)
      sql += " OR instr(lower(CAST(" + sql_identifier(c) + " AS TEXT)), lower(?1)) > 0";
  }
  sql += " ORDER BY name LIMIT ?2";
  std::lock_guard<std::mutex> lock(mutex_);
  StatusOr<Statement> s = lib->db->prepare(sql);
  if (!s.ok()) return api_error(500, s.status().message());
  if (!needle.empty()) sqlite3_bind_text(s->get(), 1, needle.data(), static_cast<int>(needle.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int64(s->get(), 2, limit);
  json list = json::array();
  int rc;
  while ((rc = sqlite3_step(s->get())) == SQLITE_ROW) {
    json row;
    row["name"] = column_text(s->get(), 0);
    for (int c = 0; c < 6; ++c) row[kFactColumns[c]] = column_json(s->get(), c + 1);
    json user = json::object();
    for (std::size_t c = 0; c < user_columns.size(); ++c)
      user[user_columns[c]] = column_json(s->get(), static_cast<int>(c) + 7);
    row["user"] = user;
    list.push_back(row);
  }
  if (rc != SQLITE_DONE) return api_error(500, db_message(lib->db->handle()));
  json sources{{"self", self_.label}, {"compare", compare_.db ? json(compare_.label) : json(nullptr)}};
  return json_response(json{{"table", table_}, {"user_columns", user_columns}, {"sources", sources}, {"clips", list}});
}

bool LibraryApi::find(Library& lib, const std::string& name, Facts* out, ApiResponse* error) {
  std::string sql = "SELECT name";
  for (const char* c : kFactColumns) sql += std::string(", ") + c;
  for (const std::string& c : lib.user_columns) sql += ", " + sql_identifier(c);
  sql += ", hash FROM " + sql_identifier(table_) + " WHERE name = ?1";
  StatusOr<Statement> s = lib.db->prepare(sql);
  if (!s.ok()) {
    *error = api_error(500, s.status().message());
    return false;
  }
  sqlite3_bind_text(s->get(), 1, name.data(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s->get());
  if (rc != SQLITE_ROW) {
    *error = rc == SQLITE_DONE ? api_error(404, "no clip named that") : api_error(500, db_message(lib.db->handle()));
    return false;
  }
  out->row["name"] = column_text(s->get(), 0);
  for (int c = 0; c < 6; ++c) out->row[kFactColumns[c]] = column_json(s->get(), c + 1);
  json user = json::object();
  for (std::size_t c = 0; c < lib.user_columns.size(); ++c)
    user[lib.user_columns[c]] = column_json(s->get(), static_cast<int>(c) + 7);
  out->row["user"] = user;
  out->hash = column_text(s->get(), static_cast<int>(lib.user_columns.size()) + 7);
  out->frames = sqlite3_column_int(s->get(), 1);
  out->progressive = is_progressive(column_text(s->get(), 3));
  out->max_level = max_level(column_text(s->get(), 3), sqlite3_column_int(s->get(), 5), out->frames);
  out->row["max_level"] = out->max_level;
  out->row["preview_level"] = preview_level(out->max_level);
  return true;
}

bool LibraryApi::frame_count(Library& lib, const std::string& name, int* frames, ApiResponse* error) {
  Facts facts;
  if (!find(lib, name, &facts, error)) return false;
  *frames = facts.frames;
  return true;
}

bool LibraryApi::read_for_level(Library& lib, const Facts& facts, int level, int layer, std::string* stream, int* left,
                                ApiResponse* error) {
  const int read_level = facts.progressive ? level : 0;
  *left = level - read_level;
  return read_clip(lib, facts.row["name"].get<std::string>(), read_level, layer, stream, error);
}

bool LibraryApi::read_clip(Library& lib, const std::string& name, int level, int layer, std::string* stream,
                           ApiResponse* error) {
  StatusOr<Statement> s =
      lib.db->prepare("SELECT clip FROM " + sql_identifier(table_) + " WHERE name = ?1 AND level = ?2 AND layer = ?3");
  if (!s.ok()) {
    *error = api_error(500, s.status().message());
    return false;
  }
  sqlite3_bind_text(s->get(), 1, name.data(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int(s->get(), 2, level);
  sqlite3_bind_int(s->get(), 3, layer);
  const int rc = sqlite3_step(s->get());
  if (rc != SQLITE_ROW) {
    *error = rc == SQLITE_DONE ? api_error(404, "no clip named that") : api_error(500, db_message(lib.db->handle()));
    return false;
  }
  const void* blob = sqlite3_column_blob(s->get(), 0);
  stream->assign(static_cast<const char*>(blob), static_cast<std::size_t>(sqlite3_column_bytes(s->get(), 0)));
  return true;
}

ApiResponse LibraryApi::clip(const ApiParams& p) {
  std::string name;
  ApiResponse error;
  Library* lib = nullptr;
  if (!source(p, "self", &lib, &error)) return error;
  if (!text_param(p, "name", &name, &error)) return error;
  std::lock_guard<std::mutex> lock(mutex_);
  Facts facts;
  if (!find(*lib, name, &facts, &error)) return error;
  // The skeleton from the smallest stream read as it is stored: the coarsest preview of a
  // progressive codec, the stored stream of the others.
  std::string stream;
  int left = 0;
  if (!read_for_level(*lib, facts, facts.max_level, kFullQuality, &stream, &left, &error)) return error;
  StatusOr<StreamInfo> info = read_stream_info(reinterpret_cast<const std::uint8_t*>(stream.data()), stream.size());
  if (!info.ok()) return api_error(500, info.status().message());
  json joints = json::array();
  for (const Node& n : info->skeleton.nodes)
    joints.push_back(json{{"name", n.name}, {"parent", n.parent}, {"end_site", n.is_end_site}});
  facts.row["joints"] = joints;
  facts.row["layers"] = info->layers;
  return json_response(facts.row);
}

ApiResponse LibraryApi::positions(const ApiParams& p) {
  std::string name;
  ApiResponse error;
  Library* lib = nullptr;
  if (!source(p, "self", &lib, &error)) return error;
  if (!text_param(p, "name", &name, &error)) return error;
  long level = 0;
  long layer = 0;
  if (!int_param(p, "level", 0, 30, 0, &level, &error) ||
      !int_param(p, "layer", 0, kFullQuality, kFullQuality, &layer, &error))
    return error;
  std::lock_guard<std::mutex> lock(mutex_);
  Facts facts;
  if (!find(*lib, name, &facts, &error)) return error;
  if (level > facts.max_level) return api_error(400, "level must be 0.." + std::to_string(facts.max_level));
  long from = 0;
  long to = 0;
  if (!int_param(p, "from", 0, facts.frames - 1, 0, &from, &error) ||
      !int_param(p, "to", from, facts.frames - 1, facts.frames - 1, &to, &error))
    return error;
  // The whole clip at quality layers 0..`layer`, as read_for_level reads it (progressive
  // codecs: only the chunks of `level` and those layers), then the rows of the frames
  // k x 2^level in from..to through motion_positions at the level still to apply and the layer.
  std::string stream;
  int left = 0;
  if (!read_for_level(*lib, facts, static_cast<int>(level), static_cast<int>(layer), &stream, &left, &error))
    return error;
  const long step = 1L << level;
  const long first = (from + step - 1) / step;  // k of the first frame k x 2^level and of the last
  const long last = to / step;
  if (first > last) return api_error(400, "no frame k x 2^level lies in from..to");
  const int shift = static_cast<int>(level) - left;  // frames of the stream read are full-rate frames >> shift
  StatusOr<StreamInfo> info = read_stream_info(reinterpret_cast<const std::uint8_t*>(stream.data()), stream.size());
  if (!info.ok()) return api_error(500, info.status().message());
  const std::size_t nodes = static_cast<std::size_t>(info->skeleton.node_count());
  const std::size_t count = static_cast<std::size_t>(last - first + 1) * nodes * 3;
  if (count * sizeof(float) > kMaxPositionBytes)
    return api_error(413, "the range is too long: at most " + std::to_string(kMaxPositionBytes) + " bytes per request");
  StatusOr<Statement> s = lib->db->prepare("SELECT x, y, z FROM motion_positions(?1, ?2, ?3, ?4, ?5)");
  if (!s.ok()) return api_error(500, s.status().message());
  sqlite3_bind_blob(s->get(), 1, stream.data(), static_cast<int>(stream.size()), SQLITE_STATIC);
  sqlite3_bind_int64(s->get(), 2, (first * step) >> shift);
  sqlite3_bind_int64(s->get(), 3, (last * step) >> shift);
  sqlite3_bind_int(s->get(), 4, left);
  sqlite3_bind_int64(s->get(), 5, layer);
  std::vector<float> out;
  out.reserve(count);
  int rc;
  while ((rc = sqlite3_step(s->get())) == SQLITE_ROW)
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(sqlite3_column_double(s->get(), c)));
  if (rc != SQLITE_DONE) return api_error(500, db_message(lib->db->handle()));
  if (out.size() != count) return api_error(500, "motion_positions gave an unexpected row count");
  ApiResponse r;
  r.content_type = "application/octet-stream";
  r.body.resize(out.size() * sizeof(float));
  std::memcpy(r.body.data(), out.data(), r.body.size());  // little-endian hosts (x86-64, arm64)
  r.headers["X-Motion-Frames"] = std::to_string(last - first + 1);
  r.headers["X-Motion-Nodes"] = std::to_string(nodes);
  r.headers["X-Motion-First-Frame"] = std::to_string(first * step);
  r.headers["X-Motion-Frame-Step"] = std::to_string(step);
  r.headers["X-Motion-Level"] = std::to_string(level);
  r.headers["X-Motion-Layer"] = std::to_string(std::min<long>(layer, info->layers - 1));
  r.headers["X-Motion-Stream-Bytes"] = std::to_string(stream.size());
  return r;
}

ApiResponse LibraryApi::thumbnail(const ApiParams& p) {
  std::string name;
  ApiResponse error;
  Library* lib = nullptr;
  if (!source(p, "self", &lib, &error)) return error;
  if (!text_param(p, "name", &name, &error)) return error;
  FilmstripOptions o;
  long poses = 0;
  long width = 0;
  long height = 0;
  long layer = 0;
  if (!int_param(p, "layer", 0, kFullQuality, kFullQuality, &layer, &error) ||
      !int_param(p, "poses", 1, kMaxFilmstripPoses, 6, &poses, &error) ||
      !int_param(p, "width", 16, 1024, 480, &width, &error) || !int_param(p, "height", 16, 1024, 96, &height, &error))
    return error;
  auto v = p.find("view");
  if (v != p.end() && !parse_filmstrip_view(v->second, &o.view))
    return api_error(400, "view must be front, side or top");
  o.poses = static_cast<int>(poses);
  o.width = static_cast<int>(width);
  o.height = static_cast<int>(height);
  std::string stream;
  int left = 0;
  std::string key;
  ApiResponse r;
  r.content_type = "image/png";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Facts facts;
    if (!find(*lib, name, &facts, &error)) return error;
    key = std::string(lib == &self_ ? "self\n" : "compare\n") + name + '\n' + facts.hash + '\n' +
          std::to_string(poses) + 'x' + std::to_string(width) + 'x' + std::to_string(height) + 'x' +
          std::to_string(static_cast<int>(o.view)) + 'x' + std::to_string(layer);
    {
      std::lock_guard<std::mutex> cached(cache_mutex_);
      auto it = thumbnails_.find(key);
      if (it != thumbnails_.end()) {
        r.body = it->second;
        return r;
      }
    }
    if (!read_for_level(*lib, facts, preview_level(facts.max_level), static_cast<int>(layer), &stream, &left, &error))
      return error;
  }
  const auto* data = reinterpret_cast<const std::uint8_t*>(stream.data());
  StatusOr<StreamInfo> info = read_stream_info(data, stream.size());
  if (!info.ok()) return api_error(500, info.status().message());
  StatusOr<Clip> clip = decode_stream_level(data, stream.size(), left, 0, info->frames - 1, static_cast<int>(layer));
  if (!clip.ok()) return api_error(500, clip.status().message());
  StatusOr<std::vector<std::uint8_t>> png = draw_filmstrip(*clip, o);
  if (!png.ok()) return api_error(400, png.status().message());
  r.body.assign(png->begin(), png->end());
  std::lock_guard<std::mutex> cached(cache_mutex_);
  if (thumbnails_.size() >= kMaxCachedThumbnails) thumbnails_.clear();
  thumbnails_[key] = r.body;
  return r;
}

}  // namespace motion::cli
