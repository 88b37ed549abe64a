// Stage 0 I/O, Draco (libdraco): reader that refuses an impossible face count before libdraco
// allocates for it, and writer (n-gons ear-clipped, float32 or quantized positions).
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <draco/compression/config/compression_shared.h>
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/compression/point_cloud/point_cloud_decoder.h>
#include <draco/core/varint_decoding.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>
#include <draco/metadata/metadata_decoder.h>

#include "core/errors.h"
#include "io/formats.h"
#include "io/triangulate.h"

namespace dupin::io {

namespace {

// libdraco sizes its tables from the face count in the connectivity header before it reads any
// connectivity (edgebreaker reserves and fills 3 x num_faces corners): a 30-byte body claiming
// 1.2e9 faces made it allocate 5 GB (found by CI's fuzz run). The count is read here first, the
// way Draco 1.5 reads it, and refused when over `max_faces` or more than the bytes could hold.
// Edgebreaker needs about 2 bits a face and a regular grid's positions predict to almost nothing,
// so 64 faces a byte leaves a margin over any genuine file.
constexpr long long kDracoMaxFacesPerByte = 64;

void check_draco_face_claim(std::string_view s, long long max_faces) {
  draco::DecoderBuffer b;
  b.Init(s.data(), s.size());
  draco::DracoHeader h;
  if (!draco::PointCloudDecoder::DecodeHeader(&b, &h).ok() || h.encoder_type != draco::TRIANGULAR_MESH)
    return;  // the decoder itself names what is wrong
  const uint16_t version = DRACO_BITSTREAM_VERSION(h.version_major, h.version_minor);
  b.set_bitstream_version(version);
  if (version >= DRACO_BITSTREAM_VERSION(1, 3) && (h.flags & METADATA_FLAG_MASK)) {
    draco::GeometryMetadata metadata;
    if (!draco::MetadataDecoder().DecodeGeometryMetadata(&b, &metadata)) return;
  }
  // Counts are varints from bitstream 2.0 on (2.2 for the sequential method), uint32 before.
  auto read_count = [&](uint16_t varint_from, uint32_t& v) {
    return version < varint_from ? b.Decode(&v) : draco::DecodeVarint(&v, &b);
  };
  uint32_t faces = 0, ignored = 0;
  if (h.encoder_method == draco::MESH_SEQUENTIAL_ENCODING) {
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 2), faces)) return;
  } else if (h.encoder_method == draco::MESH_EDGEBREAKER_ENCODING) {
    uint8_t traversal;
    if (!b.Decode(&traversal)) return;
    if (version < DRACO_BITSTREAM_VERSION(2, 2) && !read_count(DRACO_BITSTREAM_VERSION(2, 0), ignored))
      return;  // num_new_vertices
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 0), ignored)) return;  // num_encoded_vertices
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 0), faces)) return;
  } else {
    return;
  }
  if (static_cast<long long>(faces) > kDracoMaxFacesPerByte * static_cast<long long>(s.size()) + 1024)
    throw IOError("io: draco: the header claims " + std::to_string(faces) + " faces, more than " +
                  std::to_string(s.size()) + " bytes can encode (corrupt or truncated)");
  if (faces > max_faces)
    throw TooLarge("io: draco: the mesh claims " + std::to_string(faces) + " faces, over the limit of " +
                       std::to_string(max_faces), "body");
}

}  // namespace

RawMesh read_draco(std::string_view s, long long max_faces) {
  check_draco_face_claim(s, max_faces);
  draco::DecoderBuffer buf;
  buf.Init(s.data(), s.size());
  auto type = draco::Decoder::GetEncodedGeometryType(&buf);
  if (!type.ok()) throw IOError("io: draco: " + type.status().error_msg_string());
  if (type.value() != draco::TRIANGULAR_MESH)
    throw IOError("io: draco: the buffer holds a point cloud, not a triangle mesh");
  draco::Decoder dec;
  auto res = dec.DecodeMeshFromBuffer(&buf);
  if (!res.ok()) throw IOError("io: draco: " + res.status().error_msg_string());
  const draco::Mesh& dm = *res.value();
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos || pos->num_components() < 3) throw IOError("io: draco: mesh has no 3D POSITION attribute");
  RawMesh m;
  // Vertices are the distinct position values; points (corners with other attributes) map onto them.
  // Decoded positions are float (quantized ones are dequantized by the decoder). GetValue
  // bounds-checks against the buffer, unlike ConvertValue on a corrupt attribute.
  const auto dt = pos->data_type();
  if (dt != draco::DT_FLOAT32 && dt != draco::DT_FLOAT64)
    throw IOError("io: draco: POSITION attribute must be float32 or float64");
  m.V.resize(pos->size());
  for (uint32_t i = 0; i < pos->size(); ++i) {
    bool ok;
    if (dt == draco::DT_FLOAT32) {
      std::array<float, 3> c{};  // zeroed: copied into m.V[i] before `ok` is checked
      ok = pos->GetValue<float, 3>(draco::AttributeValueIndex(i), &c);
      m.V[i] = Vec3(c[0], c[1], c[2]);
    } else {
      std::array<double, 3> c{};
      ok = pos->GetValue<double, 3>(draco::AttributeValueIndex(i), &c);
      m.V[i] = Vec3(c[0], c[1], c[2]);
    }
    if (!ok) throw IOError("io: draco: position " + std::to_string(i) + " lies outside the attribute buffer");
  }
  m.F.resize(dm.num_faces());
  for (uint32_t f = 0; f < dm.num_faces(); ++f) {
    const auto& face = dm.face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k)
      if (face[k].value() >= dm.num_points())
        throw IOError("io: draco: face " + std::to_string(f) + " refers to point " +
                      std::to_string(face[k].value()) + " of " + std::to_string(dm.num_points()));
    m.F[f] = {static_cast<int>(pos->mapped_index(face[0]).value()),
              static_cast<int>(pos->mapped_index(face[1]).value()),
              static_cast<int>(pos->mapped_index(face[2]).value())};
  }
  return m;
}

std::string write_draco(const PolyMesh& m, int bits) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(m.F.size());
  for (const auto& f : m.F) triangulate_polygon(m.V, f.data(), static_cast<int>(f.size()), tris);
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(m.V.size()));
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  int att = dm.AddAttribute(ga, true, static_cast<uint32_t>(m.V.size()));
  for (size_t i = 0; i < m.V.size(); ++i) {
    float c[3] = {static_cast<float>(m.V[i].x()), static_cast<float>(m.V[i].y()), static_cast<float>(m.V[i].z())};
    dm.attribute(att)->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), c);
  }
  for (const auto& t : tris)
    dm.AddFace({draco::PointIndex(t[0]), draco::PointIndex(t[1]), draco::PointIndex(t[2])});
  draco::Encoder enc;
  if (bits > 0) enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, std::min(bits, 30));
  draco::EncoderBuffer out;
  auto st = enc.EncodeMeshToBuffer(dm, &out);
  if (!st.ok()) throw IOError("io: draco: encoding failed: " + st.error_msg_string());
  return std::string(out.data(), out.size());
}

}  // namespace dupin::io
