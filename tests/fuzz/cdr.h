#pragma once
// XCDR1 bytes <-> DDS samples through Cyclone DDS's own CDR stream code: the path a received
// sample takes before dtmpc sees it (ddsi_serdata_default: dds_stream_normalize checks and
// byte-swaps the payload, dds_stream_read_sample builds the sample). For the fuzz target of the
// DDS sample decoders and its seed corpus (tests/fuzz/make_seeds.cc).
//
// Wire form: the 4-byte encapsulation header (0x00 0x01 = CDR little endian, 0x00 0x00 = CDR
// big endian, then 2 option bytes), then the payload.

#include <cstdint>
#include <string>
#include <vector>

#include <dds/dds.h>

namespace dtmpc::fuzz {

/// Reads `bytes` as a sample of `desc` into `*sample` (zeroed storage of desc->m_size bytes).
/// Returns false, with *error set, when the header is not plain CDR or Cyclone's normalizer
/// refuses the payload (then *sample is untouched). The caller frees a read sample with
/// dds_sample_free(sample, desc, DDS_FREE_CONTENTS).
bool read_cdr(const dds_topic_descriptor_t* desc, const std::uint8_t* bytes, std::size_t size,
              void* sample, std::string* error);

/// The little-endian wire form of `sample`.
std::vector<std::uint8_t> write_cdr(const dds_topic_descriptor_t* desc, const void* sample);

}  // namespace dtmpc::fuzz
