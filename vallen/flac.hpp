#pragma once
// FLAC <-> int16 for Vallen transient blobs (DataFormat 2), through libFLAC.
#include <cstdint>
#include <string>
#include <vector>

namespace hvi::vallen::flac {

// Decodes a complete mono FLAC stream of exactly `expected` samples (at most
// 16 bits each). InputError(where, ...) for a truncated or corrupt stream,
// more than one channel, or a sample count other than `expected`.
std::vector<std::int16_t> decode(const unsigned char* data, std::size_t bytes, std::size_t expected,
                                 const std::string& where);

// A mono 16-bit FLAC stream of `samples` (the rate only fills the header).
std::vector<unsigned char> encode(const std::vector<std::int16_t>& samples,
                                  unsigned sample_rate_hz);

}  // namespace hvi::vallen::flac
