// libFuzzer target: the extension's SQL functions fed random BLOBs, ranges and options.
//
// Input:
//   byte 0     statement (low 7 bits, modulo the list below); bit 7: a 4000-byte
//              SQLITE_LIMIT_LENGTH instead of 1 MiB (the SQLITE_TOOBIG paths)
//   byte 1     argument types: bit 0 the payload as TEXT (else BLOB); bit 1 from as
//              REAL, bit 2 from as TEXT; bit 3 from NULL; bit 4 to NULL; bit 5 level
//              NULL; bit 6 joint by name (the options text) instead of index; bit 7
//              repair the payload's stream checksums (fuzz_support.h)
//   bytes 2..3 from (int16 LE), 4..5 to (int16 LE), 6 level (int8), 7 joint (u8)
//   byte 8     options length L, then L bytes of options JSON (or a joint name)
//   the rest   the payload: a motion stream or BVH text
//
// Checks: no crash, hang, leak or UB; every statement ends with a result code
// an SQL function may give on bad input (fuzz_sqlite.h: acceptable_rc), never
// SQLITE_MISUSE, SQLITE_INTERNAL or SQLITE_NOMEM; results never exceed the
// connection's length limit.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_sqlite.h"

namespace {

// ?1 payload, ?2 options, ?3 from, ?4 to, ?5 level, ?6 joint.
const char* const kStatements[] = {
    "SELECT length(m), motion_info(m), motion_decode(m, ?3, ?4) FROM (SELECT motion_encode(?1, ?2) AS m)",
    "SELECT motion_decode(?1, ?3, ?4)",
    "SELECT length(p), motion_info(p), motion_frames(p) FROM (SELECT motion_preview(?1, ?5) AS p)",
    ("SELECT motion_info(?1), motion_frames(?1), motion_frame_time(?1), motion_duration(?1), "
     "motion_joint_count(?1), motion_codec(?1)"),
    "SELECT count(*), total(x + y + z), max(time) FROM motion_trajectory(?1, ?6, ?3, ?4)",
    "SELECT count(*), total(x), max(frame) FROM motion_positions(?1, ?3, ?4, ?5)",
    "SELECT * FROM motion_joints(?1)",
    "SELECT count(*), total(value) FROM motion_channels(?1, ?3, ?4)",
    "SELECT motion_decode(?1), motion_decode(?1, ?3)",
    "SELECT frame, x FROM motion_trajectory WHERE motion = ?1 AND joint = ?6 AND from_frame = ?3",
    "SELECT frame, joint, x FROM motion_positions(?1, ?3, ?4) ORDER BY frame LIMIT 50",
    "SELECT length(motion_preview(motion_encode(?1, ?2), ?5))",
    "SELECT j.name, t.frame, t.x FROM motion_joints(?1) j, motion_trajectory(?1, j.id, ?3, ?4) t LIMIT 200",
    "SELECT motion_frames(motion_encode(?1))",
    "SELECT is_end_site, channels FROM motion_joints(?1) WHERE is_end_site = 0",
};
constexpr std::size_t kStatementCount = sizeof(kStatements) / sizeof(kStatements[0]);

sqlite3* db() {
  static sqlite3* connection = motion_fuzz::open_motion_db();
  return connection;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  const std::size_t which = (data[0] & 0x7F) % kStatementCount;
  const unsigned types = data[1];
  const int from = static_cast<std::int16_t>(data[2] | (data[3] << 8));
  const int to = static_cast<std::int16_t>(data[4] | (data[5] << 8));
  const int level = static_cast<std::int8_t>(data[6]);
  const int joint = data[7];
  std::size_t options_size = data[8];
  if (options_size > size - 9) options_size = size - 9;
  const std::string options(reinterpret_cast<const char*>(data + 9), options_size);
  std::vector<std::uint8_t> payload(data + 9 + options_size, data + size);
  if (types & 128) motion_fuzz::repair_checksums(&payload);

  sqlite3* c = db();
  const int limit = (data[0] & 0x80) ? 4000 : 1 << 20;
  sqlite3_limit(c, SQLITE_LIMIT_LENGTH, limit);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(c, kStatements[which], -1, &s, nullptr) != SQLITE_OK) {
    MOTION_FUZZ_CHECK(false, sqlite3_errmsg(c));
  }
  const int params = sqlite3_bind_parameter_count(s);
  auto bind = [&](int i, auto&& f) {
    if (i <= params) f();
  };
  bind(1, [&] {
    const int n = static_cast<int>(payload.size());
    if (types & 1) sqlite3_bind_text(s, 1, reinterpret_cast<const char*>(payload.data()), n, SQLITE_TRANSIENT);
    else sqlite3_bind_blob(s, 1, payload.data(), n, SQLITE_TRANSIENT);
  });
  bind(2, [&] {
    if (options_size == 0) sqlite3_bind_null(s, 2);
    else sqlite3_bind_text(s, 2, options.data(), static_cast<int>(options.size()), SQLITE_TRANSIENT);
  });
  bind(3, [&] {
    if (types & 8) sqlite3_bind_null(s, 3);
    else if (types & 2) sqlite3_bind_double(s, 3, from + (types & 4 ? 0.5 : 0.0));
    else if (types & 4) sqlite3_bind_text(s, 3, std::to_string(from).c_str(), -1, SQLITE_TRANSIENT);
    else sqlite3_bind_int(s, 3, from);
  });
  bind(4, [&] {
    if (types & 16) sqlite3_bind_null(s, 4);
    else sqlite3_bind_int(s, 4, to);
  });
  bind(5, [&] {
    if (types & 32) sqlite3_bind_null(s, 5);
    else sqlite3_bind_int(s, 5, level);
  });
  bind(6, [&] {
    if (types & 64) sqlite3_bind_text(s, 6, options.data(), static_cast<int>(options.size()), SQLITE_TRANSIENT);
    else sqlite3_bind_int(s, 6, joint - 1);
  });
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const int bytes = sqlite3_column_bytes(s, i);
      MOTION_FUZZ_CHECK(bytes <= limit, "a result over SQLITE_LIMIT_LENGTH");
    }
  }
  if (!motion_fuzz::acceptable_rc(rc)) {
    std::fprintf(stderr, "statement ended with %d: %s\n", rc, sqlite3_errmsg(c));
    std::abort();
  }
  sqlite3_finalize(s);
  return 0;
}
