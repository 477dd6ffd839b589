// Internal to the extension: what every SQL entry point shares. Include this
// (not sqlite3ext.h directly) in every extension file but motion_extension.cc.
#pragma once

#include <sqlite3ext.h>

#include <cstdint>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "motion/status.h"
#include "sql_work_scope.h"

SQLITE_EXTENSION_INIT3

namespace motion::sql {

// Sets the function's error from `status`: message "motion: <message>", and
// SQLITE_TOOBIG / SQLITE_NOMEM / SQLITE_ERROR as the code says.
void result_status(sqlite3_context* ctx, const Status& status);

// Each returns SQLITE_OK or an SQLite error code; called once from sqlite3_motion_init.
int register_scalar_functions(sqlite3* db);
int register_table_functions(sqlite3* db);
int register_library_module(sqlite3* db);
int register_search_function(sqlite3* db);  // motion_search (search_vtab.cc)

// Flags of every pure function: the same arguments always give the same result
// and no side effect (safe in views, triggers, indexes and generated columns).
inline constexpr int kPureFunction = SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS;

// The bytes of a BLOB (or TEXT) argument. The pointer is SQLite's: valid while
// the argument is, that is until the function returns.
struct Bytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// The bytes of a motion stream argument; `what` names it in the message
// ("motion_decode: m"). Fails with kInvalidArgument for INTEGER, REAL and NULL.
StatusOr<Bytes> stream_arg(sqlite3_value* v, const char* what);
// The same for a text argument (BVH, JSON) given as TEXT or BLOB.
StatusOr<Bytes> text_arg(sqlite3_value* v, const char* what);
inline std::string_view as_text(const Bytes& b) { return {reinterpret_cast<const char*>(b.data), b.size}; }

// How messages name an SQLite type: "an INTEGER", "a REAL", "TEXT", "a BLOB", "NULL".
const char* sql_type_name(int type);

// A frame number or level argument: INTEGER (or a REAL with an integral value)
// within int; `name` ("from", "level") goes into the message. Fails with
// kInvalidArgument.
StatusOr<int> int_arg(sqlite3_value* v, const char* name);

// True when `v` is SQL NULL (an omitted optional argument may be passed as NULL).
inline bool is_null(sqlite3_value* v) { return v == nullptr || sqlite3_value_type(v) == SQLITE_NULL; }

// sqlite3_limit(db, SQLITE_LIMIT_LENGTH, -1): the largest TEXT or BLOB allowed.
std::size_t length_limit(sqlite3* db);
// kLimit "<what> would take at least N bytes, over this connection's
// SQLITE_LIMIT_LENGTH of M" when `bytes` (a lower bound of a result's size,
// known before computing it) exceeds the limit; result_status turns it into
// SQLITE_TOOBIG.
Status check_length(sqlite3* db, std::size_t bytes, const char* what);

// Sets a BLOB / TEXT result (copied), or SQLITE_TOOBIG when it is over the
// connection's length limit.
void result_blob(sqlite3_context* ctx, const std::vector<std::uint8_t>& bytes);
void result_text(sqlite3_context* ctx, std::string_view text);

// Runs `body` under the work limits of the context's connection
// (SqlWorkScope) so that no exception leaves it: std::bad_alloc becomes
// sqlite3_result_error_nomem, anything else an error naming the exception.
template <typename Body>
void guarded(sqlite3_context* ctx, Body&& body) noexcept {
  try {
    SqlWorkScope limits(sqlite3_context_db_handle(ctx));
    body();
  } catch (const std::bad_alloc&) {
    sqlite3_result_error_nomem(ctx);
  } catch (const std::exception& e) {
    result_status(ctx, Status(ErrorCode::kInvalidArgument, std::string("internal error: ") + e.what()));
  } catch (...) {
    result_status(ctx, Status(ErrorCode::kInvalidArgument, "internal error"));
  }
}

// For virtual table methods: sets vtab->zErrMsg to "motion: <message>" and
// returns SQLITE_TOOBIG for kLimit, SQLITE_INTERRUPT for kInterrupted, else SQLITE_ERROR.
int vtab_status(sqlite3_vtab* vtab, const Status& status);

// Runs `body` (returning an SQLite result code) under the work limits of
// `db` (SqlWorkScope) so that no exception leaves it: std::bad_alloc gives SQLITE_NOMEM, anything else SQLITE_ERROR
// with the exception's text in vtab->zErrMsg.
template <typename Body>
int guarded_vtab(sqlite3_vtab* vtab, sqlite3* db, Body&& body) noexcept {
  try {
    SqlWorkScope limits(db);
    return body();
  } catch (const std::bad_alloc&) {
    return SQLITE_NOMEM;
  } catch (const std::exception& e) {
    return vtab_status(vtab, Status(ErrorCode::kInvalidArgument, std::string("internal error: ") + e.what()));
  } catch (...) {
    return vtab_status(vtab, Status(ErrorCode::kInvalidArgument, "internal error"));
  }
}

}  // namespace motion::sql
