#include "vallen/flac.hpp"

#include <FLAC/stream_decoder.h>
#include <FLAC/stream_encoder.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "core/error.hpp"

namespace hvi::vallen::flac {

namespace {

struct DecoderDelete {
  void operator()(FLAC__StreamDecoder* d) const { FLAC__stream_decoder_delete(d); }
};
struct EncoderDelete {
  void operator()(FLAC__StreamEncoder* e) const { FLAC__stream_encoder_delete(e); }
};

struct Source {
  const unsigned char* data;
  std::size_t size, pos = 0;
  std::size_t expected;
  std::vector<std::int16_t> out;
  std::string problem;  // first decoding problem, empty if none
};

FLAC__StreamDecoderReadStatus read_cb(const FLAC__StreamDecoder*, FLAC__byte buffer[],
                                      size_t* bytes, void* client) {
  auto& s = *static_cast<Source*>(client);
  if (*bytes == 0) return FLAC__STREAM_DECODER_READ_STATUS_ABORT;
  const std::size_t n = std::min(*bytes, s.size - s.pos);
  if (n == 0) {
    *bytes = 0;
    return FLAC__STREAM_DECODER_READ_STATUS_END_OF_STREAM;
  }
  std::memcpy(buffer, s.data + s.pos, n);
  s.pos += n;
  *bytes = n;
  return FLAC__STREAM_DECODER_READ_STATUS_CONTINUE;
}

FLAC__StreamDecoderWriteStatus write_cb(const FLAC__StreamDecoder*, const FLAC__Frame* frame,
                                        const FLAC__int32* const buffer[], void* client) {
  auto& s = *static_cast<Source*>(client);
  if (frame->header.channels != 1) {
    s.problem =
        "FLAC stream has " + std::to_string(frame->header.channels) + " channels, expected 1";
    return FLAC__STREAM_DECODER_WRITE_STATUS_ABORT;
  }
  if (frame->header.bits_per_sample > 16) {
    s.problem = "FLAC stream has " + std::to_string(frame->header.bits_per_sample) +
                " bits per sample, expected at most 16";
    return FLAC__STREAM_DECODER_WRITE_STATUS_ABORT;
  }
  const std::size_t n = frame->header.blocksize;
  if (s.out.size() + n > s.expected) {
    s.problem = "FLAC stream holds more than the " + std::to_string(s.expected) +
                " samples the record states";
    return FLAC__STREAM_DECODER_WRITE_STATUS_ABORT;
  }
  for (std::size_t i = 0; i < n; ++i) s.out.push_back(static_cast<std::int16_t>(buffer[0][i]));
  return FLAC__STREAM_DECODER_WRITE_STATUS_CONTINUE;
}

void error_cb(const FLAC__StreamDecoder*, FLAC__StreamDecoderErrorStatus status, void* client) {
  auto& s = *static_cast<Source*>(client);
  if (s.problem.empty())
    s.problem =
        std::string("corrupt FLAC stream (") + FLAC__StreamDecoderErrorStatusString[status] + ")";
}

FLAC__StreamEncoderWriteStatus encode_write(const FLAC__StreamEncoder*, const FLAC__byte buffer[],
                                            size_t bytes, uint32_t, uint32_t, void* client) {
  auto& out = *static_cast<std::vector<unsigned char>*>(client);
  out.insert(out.end(), buffer, buffer + bytes);
  return FLAC__STREAM_ENCODER_WRITE_STATUS_OK;
}

}  // namespace

std::vector<std::int16_t> decode(const unsigned char* data, std::size_t bytes, std::size_t expected,
                                 const std::string& where) {
  if (!data || bytes < 4 || std::memcmp(data, "fLaC", 4) != 0)
    throw InputError(where, "blob is not a FLAC stream (no 'fLaC' marker)");
  std::unique_ptr<FLAC__StreamDecoder, DecoderDelete> dec(FLAC__stream_decoder_new());
  if (!dec) throw std::bad_alloc();
  Source src{data, bytes, 0, expected, {}, {}};
  src.out.reserve(expected);
  // MD5 checking costs a pass and a stream without a signature passes anyway.
  FLAC__stream_decoder_set_md5_checking(dec.get(), false);
  if (FLAC__stream_decoder_init_stream(dec.get(), read_cb, nullptr, nullptr, nullptr, nullptr,
                                       write_cb, nullptr, error_cb,
                                       &src) != FLAC__STREAM_DECODER_INIT_STATUS_OK)
    throw std::runtime_error("libFLAC: cannot initialise a decoder");
  const bool ok = FLAC__stream_decoder_process_until_end_of_stream(dec.get());
  FLAC__stream_decoder_finish(dec.get());
  if (!src.problem.empty()) throw InputError(where, src.problem);
  if (!ok) throw InputError(where, "undecodable FLAC stream");
  if (src.out.size() != expected)
    throw InputError(where, "FLAC stream holds " + std::to_string(src.out.size()) +
                                " samples, the record states " + std::to_string(expected) +
                                " (truncated blob?)");
  return std::move(src.out);
}

std::vector<unsigned char> encode(const std::vector<std::int16_t>& samples,
                                  unsigned sample_rate_hz) {
  std::unique_ptr<FLAC__StreamEncoder, EncoderDelete> enc(FLAC__stream_encoder_new());
  if (!enc) throw std::bad_alloc();
  std::vector<unsigned char> out;
  FLAC__stream_encoder_set_channels(enc.get(), 1);
  FLAC__stream_encoder_set_bits_per_sample(enc.get(), 16);
  // FLAC's header holds rates below 2^20 Hz; Vallen writes a placeholder, so do we.
  FLAC__stream_encoder_set_sample_rate(enc.get(), std::min(sample_rate_hz, 655350u));
  FLAC__stream_encoder_set_compression_level(enc.get(), 5);
  FLAC__stream_encoder_set_total_samples_estimate(enc.get(), samples.size());
  if (FLAC__stream_encoder_init_stream(enc.get(), encode_write, nullptr, nullptr, nullptr, &out) !=
      FLAC__STREAM_ENCODER_INIT_STATUS_OK)
    throw std::runtime_error("libFLAC: cannot initialise an encoder");
  std::vector<FLAC__int32> block;
  constexpr std::size_t kBlock = 4096;
  for (std::size_t i = 0; i < samples.size(); i += kBlock) {
    const std::size_t n = std::min(kBlock, samples.size() - i);
    block.assign(samples.begin() + static_cast<std::ptrdiff_t>(i),
                 samples.begin() + static_cast<std::ptrdiff_t>(i + n));
    if (!FLAC__stream_encoder_process_interleaved(enc.get(), block.data(),
                                                  static_cast<uint32_t>(n)))
      throw std::runtime_error("libFLAC: encoding failed");
  }
  if (!FLAC__stream_encoder_finish(enc.get())) throw std::runtime_error("libFLAC: finish failed");
  return out;
}

}  // namespace hvi::vallen::flac
