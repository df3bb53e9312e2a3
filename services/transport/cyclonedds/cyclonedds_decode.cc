// One serialised sample through Cyclone DDS's own reader path, without a
// network: dds_stream_normalize, which checks (and byte-swaps) a received
// sample before a reader keeps it, then dds_stream_read_sample, which a take
// runs, then the conversion (cdds::FromWire). For the fuzz harness
// (tests/fuzz/fuzz_wire_cyclonedds.cc).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>

#include <any>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "services/transport/cyclonedds/cyclonedds_convert.h"
#include "services/transport/cyclonedds/cyclonedds_participant.h"

namespace sigmaplan::transport {
namespace {

namespace cdds = cyclonedds;

/// The parts of a sertype that normalising and reading use, from the idlc
/// descriptor (as ddsi_sertype_default_init fills them).
struct SertypeOf {
  explicit SertypeOf(const dds_topic_descriptor_t* desc) {
    std::memset(&st, 0, sizeof st);
    st.encoding_format = CDR_ENC_FORMAT_PLAIN;
    st.write_encoding_version = CDR_ENC_VERSION_1;
    st.type.size = desc->m_size;
    st.type.align = desc->m_align;
    st.type.flagset = desc->m_flagset;
    st.type.ops.nops = dds_stream_countops(desc->m_ops, desc->m_nkeys, desc->m_keys);
    st.type.ops.ops = const_cast<std::uint32_t*>(desc->m_ops);
    st.opt_size_xcdr1 = dds_stream_check_optimize(&st.type, CDR_ENC_VERSION_1);
  }
  ddsi_sertype_default st;
};

template <class T>
bool Decode(const std::uint8_t* data, std::size_t size, std::any* out, std::string* error) {
  using W = typename cdds::Wire<T>::Type;
  const dds_topic_descriptor_t* desc = cdds::Wire<T>::Descriptor();
  // The encapsulation header: XCDR1 plain, big (0x0000) or little (0x0001) endian.
  if (size < 4 || data[0] != 0 || data[1] > 1) {
    *error = "not an XCDR1 encapsulation header";
    return false;
  }
  if (size - 4 > msgs::kMaxAnySampleBytes) {  // the configured Internal/MaxSampleSize
    *error = "larger than Cyclone DDS is configured to deliver";
    return false;
  }
  static const SertypeOf sertype(desc);
  std::vector<unsigned char> payload(data + 4, data + size);  // normalised in place
  const bool big_endian_data = data[1] == 0;
  const bool bswap = big_endian_data != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  std::uint32_t actual = 0;
  if (!dds_stream_normalize(payload.data(), static_cast<std::uint32_t>(payload.size()), bswap,
                            CDR_ENC_VERSION_1, &sertype.st, false, &actual)) {
    *error = "refused by Cyclone DDS (dds_stream_normalize)";
    return false;
  }
  W wire;
  std::memset(&wire, 0, sizeof wire);
  dds_istream_t is;
  dds_istream_init(&is, actual, payload.data(), CDR_ENC_VERSION_1);
  dds_stream_read_sample(&is, &wire, &sertype.st);
  dds_istream_fini(&is);
  T message;
  const bool ok = cdds::FromWire(wire, &message, error);
  dds_stream_free_sample(&wire, desc->m_ops);
  if (ok && out != nullptr) *out = std::move(message);
  return ok;
}

}  // namespace

bool DecodeCycloneDdsSample(msgs::MessageType type, const std::uint8_t* data, std::size_t size,
                            std::any* message, std::string* error) {
  switch (type) {
#define SIGMAPLAN_CASE(domain, pkg, wire) \
  case msgs::MessageType::k##domain:      \
    return Decode<msgs::domain>(data, size, message, error);
    SIGMAPLAN_MESSAGE_TYPES(SIGMAPLAN_CASE)
#undef SIGMAPLAN_CASE
  }
  *error = "unknown message type";
  return false;
}

}  // namespace sigmaplan::transport
