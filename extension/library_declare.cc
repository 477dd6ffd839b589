// motion_library's declaration: creating, connecting, dropping and renaming
// the table and its shadow tables (library_schema.h has their layout), and
// the module that gathers every method (library_vtab.h).
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "library_vtab.h"
#include "sql_statement.h"

namespace motion::sql {
namespace library {
namespace {

// For xCreate and xConnect, which report through *err: no exception reaches SQLite.
template <typename Body>
int guarded_construct(char** err, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return SQLITE_NOMEM;
  } catch (const std::exception& e) {
    *err = sqlite3_mprintf("motion: internal error: %s", e.what());
    return SQLITE_ERROR;
  }
}

int construct(sqlite3* db, int argc, const char* const* argv, sqlite3_vtab** out, char** err, bool create) {
  std::vector<std::string> args(argv + 3, argv + argc);
  StatusOr<TableSpec> spec = parse_table_arguments(args);
  if (!spec.ok()) {
    *err = sqlite3_mprintf("motion: %s", spec.status().message().c_str());
    return SQLITE_ERROR;
  }
  const std::string schema = argv[1];
  const std::string name = argv[2];
  if (create) {
    Status s = exec_sql(db, create_shadow_tables_sql(schema, name, *spec));
    if (!s.ok()) {
      *err = sqlite3_mprintf("motion: %s", s.message().c_str());
      return SQLITE_ERROR;
    }
  }
  int rc = sqlite3_declare_vtab(db, declare_vtab_sql(*spec, name).c_str());
  if (rc != SQLITE_OK) {
    *err = sqlite3_mprintf("motion: motion_library: %s", sqlite3_errmsg(db));
    return rc;
  }
  auto* t = new LibraryTable(db, schema, name, std::move(spec).value());
  *out = &t->base;
  return SQLITE_OK;
}

int x_create(sqlite3* db, void*, int argc, const char* const* argv, sqlite3_vtab** out, char** err) {
  return guarded_construct(err, [&] { return construct(db, argc, argv, out, err, true); });
}

int x_connect(sqlite3* db, void*, int argc, const char* const* argv, sqlite3_vtab** out, char** err) {
  return guarded_construct(err, [&] { return construct(db, argc, argv, out, err, false); });
}

int x_disconnect(sqlite3_vtab* vt) {
  delete as_table(vt);
  return SQLITE_OK;
}

int x_destroy(sqlite3_vtab* vt) {
  return guarded_vtab(vt, as_table(vt)->db, [&] {
    LibraryTable* t = as_table(vt);
    t->store.close();
    Status dropped = t->boxes.drop();
    if (dropped.ok()) dropped = t->poses.drop();
    if (!dropped.ok()) return fail(vt, t->db, dropped);
    Status s = exec_sql(t->db, "DROP TABLE IF EXISTS " + shadow_table(t->schema, t->name, "chunk") +
                                   "; DROP TABLE IF EXISTS " + shadow_table(t->schema, t->name, "model") +
                                   "; DROP TABLE IF EXISTS " + t->clip_table() + ";");
    if (!s.ok()) return fail(vt, t->db, s);
    delete t;
    return SQLITE_OK;
  });
}

int x_rename(sqlite3_vtab* vt, const char* new_name) {
  return guarded_vtab(vt, as_table(vt)->db, [&] {
    LibraryTable* t = as_table(vt);
    StatusOr<bool> shared = t->store.shares_skeletons();  // tables made before issue 13 have no _model
    if (!shared.ok()) return fail(vt, t->db, shared.status());
    t->store.close();
    std::string sql;
    for (const char* suffix : {"clip", "chunk", "model"}) {
      if (std::string(suffix) == "model" && !*shared) continue;
      sql += "ALTER TABLE " + shadow_table(t->schema, t->name, suffix) + " RENAME TO " +
             quote_identifier(std::string(new_name) + "_" + suffix) + ";";
    }
    Status s = exec_sql(t->db, sql);
    if (s.ok()) s = t->boxes.rename(new_name);
    if (s.ok()) s = t->poses.rename(new_name);
    if (!s.ok()) return fail(vt, t->db, s);
    t->name = new_name;
    t->boxes = BoxIndex(t->db, t->schema, t->name);
    t->poses = PoseIndex(t->db, t->schema, t->name);
    t->store.rename(new_name);
    return SQLITE_OK;
  });
}

int x_shadow_name(const char* suffix) { return is_shadow_suffix(suffix) ? 1 : 0; }

sqlite3_module make_module() {
  sqlite3_module m{};
  m.iVersion = 3;
  add_declare_methods(&m);
  add_plan_methods(&m);
  add_read_methods(&m);
  add_write_methods(&m);
  return m;
}

const sqlite3_module kLibraryModule = make_module();

}  // namespace

void add_declare_methods(sqlite3_module* m) {
  m->xCreate = x_create;
  m->xConnect = x_connect;
  m->xDisconnect = x_disconnect;
  m->xDestroy = x_destroy;
  m->xRename = x_rename;
  m->xShadowName = x_shadow_name;
}

}  // namespace library

int register_library_module(sqlite3* db) {
  return sqlite3_create_module_v2(db, "motion_library", &library::kLibraryModule, nullptr, nullptr);
}

}  // namespace motion::sql
