#include "cdr.h"

#include <cstdlib>
#include <cstring>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>
#include <dds/ddsrt/endian.h>

namespace dtmpc::fuzz {
namespace {

/// The parts of a default sertype that the CDR stream functions read (type size, alignment,
/// flags, the marshalling ops); no keys (the ROS messages have none) and no memcpy shortcut.
ddsi_sertype_default sertype_of(const dds_topic_descriptor_t* desc) {
  ddsi_sertype_default st;
  std::memset(&st, 0, sizeof st);
  st.encoding_format = CDR_ENC_FORMAT_PLAIN;
  st.write_encoding_version = CDR_ENC_VERSION_1;
  st.type.size = desc->m_size;
  st.type.align = desc->m_align;
  st.type.flagset = desc->m_flagset;
  st.type.ops.nops = dds_stream_countops(desc->m_ops, desc->m_nkeys, desc->m_keys);
  st.type.ops.ops = const_cast<uint32_t*>(desc->m_ops);
  return st;
}

}  // namespace

bool read_cdr(const dds_topic_descriptor_t* desc, const std::uint8_t* bytes, std::size_t size,
              void* sample, std::string* error) {
  if (size < 4) {
    *error = "shorter than the 4-byte encapsulation header";
    return false;
  }
  if (size > (1u << 24)) {
    *error = "larger than 16 MiB";
    return false;
  }
  if (bytes[0] != 0x00 || (bytes[1] != 0x00 && bytes[1] != 0x01)) {
    *error = "not a plain CDR encapsulation";
    return false;
  }
  const bool little_endian = bytes[1] == 0x01;
  const bool bswap = little_endian != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  const auto payload_size = static_cast<uint32_t>(size - 4);
  // The normalizer works in place on an 8-byte aligned copy (as in a receive buffer).
  std::vector<std::uint64_t> buffer(payload_size / 8 + 1);
  std::memcpy(buffer.data(), bytes + 4, payload_size);
  const ddsi_sertype_default st = sertype_of(desc);
  uint32_t actual = 0;
  if (!dds_stream_normalize(buffer.data(), payload_size, bswap, CDR_ENC_VERSION_1, &st, false,
                            &actual)) {
    *error = "refused by the CDR normalizer";
    return false;
  }
  dds_istream_t is;
  dds_istream_init(&is, actual, buffer.data(), CDR_ENC_VERSION_1);
  dds_stream_read_sample(&is, sample, &st);
  dds_istream_fini(&is);
  return true;
}

std::vector<std::uint8_t> write_cdr(const dds_topic_descriptor_t* desc, const void* sample) {
  const ddsi_sertype_default st = sertype_of(desc);
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, CDR_ENC_VERSION_1);
  dds_stream_write_sampleLE(&os, sample, &st);
  std::vector<std::uint8_t> out = {0x00, 0x01, 0x00, 0x00};
  out.insert(out.end(), os.x.m_buffer, os.x.m_buffer + os.x.m_index);
  dds_ostreamLE_fini(&os);
  return out;
}

}  // namespace dtmpc::fuzz
