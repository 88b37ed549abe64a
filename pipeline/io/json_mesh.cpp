// Stage 0 I/O, the JSON mesh {"vertices": [[x,y,z],...], "faces": [[i,j,k,...],...]} to and
// from an nlohmann DOM; reading bytes goes through the streaming parser instead (json_stream.h).
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/mesh_io.h"

namespace dupin {

RawMesh mesh_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InvalidInput("io: a JSON mesh must be an object with \"vertices\" and \"faces\"");
  auto vit = j.find("vertices");
  if (vit == j.end() || !vit->is_array())
    throw InvalidInput("io: JSON mesh needs \"vertices\": an array of [x, y, z]", "vertices");
  auto fit = j.find("faces");
  if (fit == j.end() || !fit->is_array())
    throw InvalidInput("io: JSON mesh needs \"faces\": an array of vertex index arrays", "faces");
  RawMesh m;
  m.V.reserve(vit->size());
  for (size_t i = 0; i < vit->size(); ++i) {
    const auto& v = (*vit)[i];
    std::string name = "vertices[" + std::to_string(i) + "]";
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      throw InvalidInput("io: " + name + " must be an array of 3 numbers", name);
    m.V.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  m.F.reserve(fit->size());
  for (size_t f = 0; f < fit->size(); ++f) {
    const auto& face = (*fit)[f];
    std::string name = "faces[" + std::to_string(f) + "]";
    if (!face.is_array()) throw InvalidInput("io: " + name + " must be an array of vertex indices", name);
    std::vector<int> idx;
    idx.reserve(face.size());
    for (size_t k = 0; k < face.size(); ++k) {
      std::string el = name + "[" + std::to_string(k) + "]";
      const auto& x = face[k];
      if (!x.is_number_integer()) throw InvalidInput("io: " + el + " must be an integer", el);
      if (x.is_number_unsigned() ? x.get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())
                                 : (x.get<int64_t>() < std::numeric_limits<int>::min() ||
                                    x.get<int64_t>() > std::numeric_limits<int>::max()))
        throw InvalidInput("io: " + el + " does not fit in a 32-bit index", el);
      idx.push_back(static_cast<int>(x.get<int64_t>()));
    }
    m.F.push_back(std::move(idx));
  }
  return m;
}

nlohmann::json mesh_to_json(const PolyMesh& m) {
  nlohmann::json V = nlohmann::json::array(), F = nlohmann::json::array();
  for (const auto& p : m.V) V.push_back({p.x(), p.y(), p.z()});
  for (const auto& f : m.F) F.push_back(f);
  return {{"vertices", std::move(V)}, {"faces", std::move(F)}};
}

}  // namespace dupin
