#include "api/codec_table.h"

#include <cstring>

#include "codecs/dwt/dwt_decoder.h"
#include "codecs/dwt/dwt_encoder.h"
#include "codecs/fkbc/fkbc_decoder.h"
#include "codecs/fkbc/fkbc_encoder.h"
#include "codecs/ibkf/ibkf_decoder.h"
#include "codecs/ibkf/ibkf_encoder.h"
#include "codecs/ikbp/ikbp_decoder.h"
#include "codecs/ikbp/ikbp_encoder.h"
#include "codecs/spblf/spblf_decoder.h"
#include "codecs/spblf/spblf_encoder.h"

namespace motion::codecs {
namespace {

// The codecs' own signatures, adapted to the table's.
StatusOr<EncodedStream> spblf_encode(const Clip& c, stream::StreamHeader h, const EncodeExtras&,
                                     const std::vector<int>* e) {
  return encode_spblf(c, std::move(h), e);
}
StatusOr<EncodedStream> ikbp_encode(const Clip& c, stream::StreamHeader h, const EncodeExtras& x,
                                    const std::vector<int>* e) {
  return encode_ikbp(c, std::move(h), x.ikbp, e);
}
StatusOr<EncodedStream> fkbc_encode(const Clip& c, stream::StreamHeader h, const EncodeExtras& x,
                                    const std::vector<int>* e) {
  return encode_fkbc(c, std::move(h), x.roi, x.fk_compensation, e, x.favour_speed);
}
StatusOr<EncodedStream> ibkf_encode(const Clip& c, stream::StreamHeader h, const EncodeExtras&,
                                    const std::vector<int>* e) {
  return encode_ibkf(c, std::move(h), e);
}
StatusOr<EncodedStream> dwt_encode(const Clip& c, stream::StreamHeader h, const EncodeExtras& x,
                                   const std::vector<int>* e) {
  return encode_dwt(c, std::move(h), e, x.favour_speed);
}

StepPlan channel_plan(const Clip& c, const stream::StreamHeader& h) { return spblf_step_plan(c.skeleton, h.shell); }
StepPlan ikbp_plan(const Clip& c, const stream::StreamHeader& h) { return ikbp_step_plan(c, h); }
StepPlan fkbc_plan(const Clip& c, const stream::StreamHeader& h) { return fkbc_step_plan(c, h.shell); }
StepPlan dwt_plan(const Clip& c, const stream::StreamHeader&) { return dwt_step_plan(c); }

const TipOps kIkbpTips{ikbp_tip_nodes, ikbp_chunk_head_size, decode_ikbp_tips};

}  // namespace

const std::vector<CodecEntry>& codec_table() {
  static const std::vector<CodecEntry> table{
      {CodecId::kSpblf, "spblf", "SPBLF", false, false, false, spblf_encode, channel_plan, decode_spblf_chunk, nullptr,
       nullptr},
      {CodecId::kIkbp, "ikbp", "IKBP", false, false, true, ikbp_encode, ikbp_plan, decode_ikbp_chunk, nullptr,
       &kIkbpTips},
      {CodecId::kFkbc, "fkbc", "FKBC", true, true, false, fkbc_encode, fkbc_plan, nullptr, fkbc_codec, nullptr},
      {CodecId::kIbkf, "ibkf", "IBKF", false, false, false, ibkf_encode, channel_plan, decode_ibkf_chunk, nullptr,
       nullptr},
      {CodecId::kDwt, "dwt", "DWT", true, false, false, dwt_encode, dwt_plan, nullptr, dwt_codec, nullptr},
  };
  return table;
}

const CodecEntry* find_codec(CodecId id) {
  for (const CodecEntry& c : codec_table()) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

const CodecEntry* find_codec_named(const char* name) {
  for (const CodecEntry& c : codec_table()) {
    if (std::strcmp(c.name, name) == 0) return &c;
  }
  return nullptr;
}

StatusOr<EncodedStream> encode_with(const CodecEntry& codec, const Clip& clip, stream::StreamHeader header,
                                    const EncodeExtras& extras, const std::vector<int>* exponents) {
  if (header.mode == CodingMode::kLossless) {
    const LosslessCoder coder = extras.favour_speed        ? LosslessCoder::kRans
                                : extras.lossless_fallback ? LosslessCoder::kRange
                                                           : kDefaultLosslessCoder;
    return encode_spblf(clip, std::move(header), nullptr, coder);
  }
  return codec.encode(clip, std::move(header), extras, exponents);
}

Status decode_chunk_with(const CodecEntry& codec, const stream::StreamHeader& h, std::size_t index,
                         const std::uint8_t* data, std::size_t size, double* rows) {
  if (h.mode == CodingMode::kLossless || !codec.decode_chunk) return decode_spblf_chunk(h, index, data, size, rows);
  return codec.decode_chunk(h, index, data, size, rows);
}

bool is_progressive(const stream::StreamHeader& h) {
  const CodecEntry* c = find_codec(h.codec);
  return c && c->progressive && h.mode != CodingMode::kLossless;
}

const TipOps* stream_tips(const stream::StreamHeader& h) {
  const CodecEntry* c = find_codec(h.codec);
  return c && h.mode != CodingMode::kLossless ? c->tips : nullptr;
}

}  // namespace motion::codecs
