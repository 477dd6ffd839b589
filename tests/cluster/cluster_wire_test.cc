// dqlite's wire format as tools/motion/cluster_wire.h writes and reads it, byte by byte,
// and answers that are cut short or hold bad type codes (refused, never read past).
#include "cluster_wire.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using motion::cli::cluster::BodyReader;
using motion::cli::cluster::BodyWriter;
using motion::cli::cluster::Request;
using motion::cli::cluster::Rows;
using motion::cli::cluster::Value;

std::string word(std::uint64_t v) {
  std::string out;
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  return out;
}

TEST(ClusterWire, ARequestIsAHeaderAndPaddedWords) {
  BodyWriter b;
  b.u64(7);
  b.text("SELECT 1");  // 9 bytes with its zero: padded to 16
  ASSERT_TRUE(b.params({Value::of_integer(-2), Value::of_text("ab"), Value::of_blob(std::string("\0x", 2)),
                        Value::null_value(), Value::of_float(0.5)})
                  .ok());
  const std::string m = b.message(Request::kQuerySql);
  std::string want = word(0);  // the header, words filled in below
  want += word(7);
  want += std::string("SELECT 1\0\0\0\0\0\0\0\0", 16);
  want += std::string("\x05\x01\x03\x04\x05\x02\0\0", 8);  // count, five type codes, padding
  want += word(static_cast<std::uint64_t>(-2));
  want += std::string("ab\0\0\0\0\0\0", 8);
  want += word(2) + std::string("\0x\0\0\0\0\0\0", 8);
  want += word(0);
  want += word(0x3fe0000000000000ULL);  // 0.5
  const std::uint64_t words = (want.size() - 8) / 8;
  want.replace(0, 8, word(words | (std::uint64_t{9} << 32)));  // QUERY_SQL is type 9
  EXPECT_EQ(m, want);
}

TEST(ClusterWire, TooManyParametersAndZeroBytesInTextAreRefused) {
  BodyWriter b;
  EXPECT_FALSE(b.params(std::vector<Value>(256, Value::of_integer(1))).ok());
  BodyWriter t;
  EXPECT_FALSE(t.params({Value::of_text(std::string("a\0b", 3))}).ok());
}

// Two columns "k", "v"; rows (1, 'x') and (NULL, blob "yz"); then the end marker.
std::string rows_body(std::uint64_t marker) {
  std::string b = word(2) + std::string("k\0\0\0\0\0\0\0", 8) + std::string("v\0\0\0\0\0\0\0", 8);
  b += std::string("\x31\0\0\0\0\0\0\0", 8) + word(1) + std::string("x\0\0\0\0\0\0\0", 8);           // types 1, 3
  b += std::string("\x45\0\0\0\0\0\0\0", 8) + word(0) + word(2) + std::string("yz\0\0\0\0\0\0", 8);  // 5, 4
  return b + word(marker);
}

TEST(ClusterWire, RowsAreDecoded) {
  const std::string body = rows_body(0xffffffffffffffffULL);
  BodyReader r(body);
  Rows rows;
  bool more = true;
  ASSERT_TRUE(r.rows(&rows, &more));
  EXPECT_FALSE(more);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(rows.columns, (std::vector<std::string>{"k", "v"}));
  ASSERT_EQ(rows.rows.size(), 2u);
  EXPECT_EQ(rows.rows[0][0], Value::of_integer(1));
  EXPECT_EQ(rows.rows[0][1], Value::of_text("x"));
  EXPECT_EQ(rows.rows[1][0], Value::null_value());
  EXPECT_EQ(rows.rows[1][1], Value::of_blob("yz"));

  const std::string part = rows_body(0xeeeeeeeeeeeeeeeeULL);
  BodyReader p(part);
  Rows again;
  ASSERT_TRUE(p.rows(&again, &more));
  EXPECT_TRUE(more);  // more rows follow in the next answer
}

TEST(ClusterWire, EveryTruncationIsRefused) {
  const std::string body = rows_body(0xffffffffffffffffULL);
  for (std::size_t n = 0; n < body.size(); ++n) {
    const std::string cut = body.substr(0, n);
    BodyReader r(cut);
    Rows rows;
    bool more = false;
    EXPECT_FALSE(r.rows(&rows, &more)) << "cut at " << n;
  }
}

TEST(ClusterWire, BadTypeCodesAndLengthsAreRefused) {
  std::string bad_type = rows_body(0xffffffffffffffffULL);
  bad_type[24] = '\x3f';  // the first row's first type code (low 4 bits) 15
  BodyReader r(bad_type);
  Rows rows;
  bool more = false;
  EXPECT_FALSE(r.rows(&rows, &more));

  std::string long_blob = rows_body(0xffffffffffffffffULL);
  long_blob.replace(64, 8, word(1ULL << 40));  // the blob's length far past the end
  BodyReader l(long_blob);
  Rows rows2;
  EXPECT_FALSE(l.rows(&rows2, &more));

  const std::string many_columns = word(1ULL << 60);
  BodyReader m(many_columns);
  Rows rows3;
  EXPECT_FALSE(m.rows(&rows3, &more));
}

}  // namespace
