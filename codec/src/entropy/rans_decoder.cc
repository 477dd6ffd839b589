#include "entropy/rans_decoder.h"

#include <algorithm>
#include <string>

#include "stream/byte_reader.h"

namespace motion::entropy {
namespace {

Status corrupt(std::size_t offset, const std::string& what) {
  return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(offset) + ": rANS tables: " + what);
}

// Every slot of a context without a table decodes to kRansInvalid, which
// leaves the state as it is and fails the decode.
const RansDecodeTable& missing_table() {
  static const RansDecodeTable t = [] {
    RansDecodeTable m{};
    std::fill(std::begin(m.symbol), std::end(m.symbol), static_cast<std::uint8_t>(kRansInvalid));
    m.freq[kRansInvalid] = static_cast<std::uint16_t>(kRansTotal);
    return m;
  }();
  return t;
}

// One table: symbol count n, then the frequencies of symbols 0..n-1 as
// varints, a 0 followed by a varint z standing for z + 1 zero frequencies.
Status read_table(stream::ByteReader& r, int alphabet, RansDecodeTable* t) {
  const std::size_t table_at = r.offset();
  const std::uint64_t n = r.varint();
  if (!r.ok()) return r.status();
  if (n < 1 || n > static_cast<std::uint64_t>(alphabet)) {
    return corrupt(table_at, "symbol count " + std::to_string(n) + " is outside 1.." + std::to_string(alphabet));
  }
  std::fill(std::begin(t->freq), std::end(t->freq), std::uint16_t{0});
  std::uint64_t sum = 0;
  for (std::uint64_t s = 0; s < n;) {
    const std::size_t at = r.offset();
    const std::uint64_t f = r.varint();
    if (!r.ok()) return r.status();
    if (f == 0) {
      const std::uint64_t z = r.varint();
      if (!r.ok()) return r.status();
      if (z >= n - 1 - s) {
        return corrupt(at, "a zero-frequency run reaches symbol " + std::to_string(n - 1) +
                               ", the last of the table (a symbol count covers symbols up to one that occurs)");
      }
      s += z + 1;
      continue;
    }
    if (f > kRansTotal) return corrupt(at, "frequency " + std::to_string(f) + " exceeds " + std::to_string(kRansTotal));
    t->freq[s] = static_cast<std::uint16_t>(f);
    t->start[s] = static_cast<std::uint16_t>(std::min<std::uint64_t>(sum, kRansTotal));
    sum += f;
    ++s;
  }
  if (sum != kRansTotal) {
    return corrupt(table_at, "frequencies sum to " + std::to_string(sum) + ", not " + std::to_string(kRansTotal));
  }
  for (std::uint64_t s = 0; s < n; ++s) {
    std::fill_n(t->symbol + t->start[s], t->freq[s], static_cast<std::uint8_t>(s));
  }
  return Status();
}

}  // namespace

Status RansDecoder::open(const std::uint8_t* data, std::size_t size, std::size_t base, int contexts, int alphabet,
                         const std::uint8_t* limits) {
  stream::ByteReader r(data, size, base);
  const std::size_t count_at = r.offset();
  const std::uint64_t count = r.varint();
  if (!r.ok()) return r.status();
  if (count > static_cast<std::uint64_t>(contexts)) {
    return corrupt(count_at,
                   std::to_string(count) + " tables for a codec of " + std::to_string(contexts) + " contexts");
  }
  tables_.resize(static_cast<std::size_t>(count));
  table_.assign(static_cast<std::size_t>(contexts), &missing_table());
  std::int64_t last = -1;
  for (RansDecodeTable& t : tables_) {
    const std::size_t at = r.offset();
    const std::uint64_t context = r.varint();
    if (!r.ok()) return r.status();
    if (context >= static_cast<std::uint64_t>(contexts)) {
      return corrupt(at, "a table for context " + std::to_string(context) + ", which the codec does not use (it has " +
                             std::to_string(contexts) + ")");
    }
    if (static_cast<std::int64_t>(context) <= last) {
      return corrupt(at, "the table of context " + std::to_string(context) + " is out of order or repeated");
    }
    last = static_cast<std::int64_t>(context);
    MOTION_RETURN_IF_ERROR(read_table(r, limits ? limits[context] : alphabet, &t));
    table_[static_cast<std::size_t>(context)] = &t;
  }
  const std::uint64_t raw_size = r.count(r.remaining(), "rANS raw-bit section size");
  raw_at_ = r.offset();
  raw_ = r.skip(static_cast<std::size_t>(raw_size), "the rANS raw-bit section");
  raw_size_ = static_cast<std::size_t>(raw_size);
  const std::uint64_t words = r.count(r.remaining() / 2, "rANS word count");
  for (std::uint32_t& x : state_) {
    const std::size_t at = r.offset();
    x = r.u32();
    if (r.ok() && x < kRansLower) return corrupt(at, "a rANS state below 2^16");
  }
  words_at_ = r.offset();
  word_ = r.skip(static_cast<std::size_t>(words) * 2, "the rANS words");
  if (!r.ok()) return r.status();
  word_end_ = word_ + words * 2;
  return Status();
}

std::uint64_t RansDecoder::raw_slow(int count) {
  if (static_cast<std::uint64_t>(count) > static_cast<std::uint64_t>(bits_) + 8 * (raw_size_ - raw_byte_)) {
    failed_ = true;
    what_ = "the raw-bit section ends early";
    return 0;
  }
  const int got = bits_;  // bits_ < count <= 64; buffer_'s bits above bits_ are 0
  std::uint64_t next = 0;
  int loaded = 0;
  while (loaded < 64 && raw_byte_ < raw_size_) {
    next |= static_cast<std::uint64_t>(raw_[raw_byte_++]) << loaded;
    loaded += 8;
  }
  const int need = count - got;  // 1..64, at most `loaded` by the check above
  const std::uint64_t low = need == 64 ? next : next & ((std::uint64_t{1} << need) - 1u);
  const std::uint64_t v = buffer_ | (low << got);
  buffer_ = need == 64 ? 0 : next >> need;
  bits_ = loaded - need;
  return v;
}

void RansDecoder::no_table() {
  failed_ = true;
  what_ = "a symbol in a context the chunk has no table for";
}

std::int64_t RansDecoder::escape(int s) {
  if (s != kRansEscape) {
    no_table();
    return 0;
  }
  const int n = static_cast<int>(raw_bits(kRansLengthBits));
  if (failed_) return 0;
  if (n == 0 || n > kRansMaxLength) {
    failed_ = true;
    what_ = "an escaped magnitude's bit length is outside 1..62";
    return 0;
  }
  const std::uint64_t v = (std::uint64_t{1} << (n - 1)) | raw_bits(n - 1);
  const bool negative = raw_bits(1) != 0;
  const std::uint64_t mag = v - 1 + static_cast<std::uint64_t>(kRansDirect) + 1;
  return negative ? -static_cast<std::int64_t>(mag) : static_cast<std::int64_t>(mag);
}

Status RansDecoder::finish() const {
  if (failed_) return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(words_at_) + ": " + what_);
  for (std::uint32_t x : state_) {
    if (x != kRansLower) {
      return Status(ErrorCode::kCorrupt, "stream offset " + std::to_string(words_at_) +
                                             ": the rANS states do not end where the encoder started them");
    }
  }
  if (word_ != word_end_) {
    return Status(ErrorCode::kCorrupt,
                  "stream offset " + std::to_string(words_at_) + ": rANS words are left after the last symbol");
  }
  // Every raw bit read, and the last byte's unused bits zero: no raw byte goes unchecked.
  // (Bits left in the buffer once every byte is in it are the last byte's unused ones.)
  if (raw_byte_ != raw_size_ || bits_ >= 8 || buffer_ != 0) {
    return Status(ErrorCode::kCorrupt,
                  "stream offset " + std::to_string(raw_at_) + ": raw bits are left after the last escaped magnitude");
  }
  return Status();
}

}  // namespace motion::entropy
