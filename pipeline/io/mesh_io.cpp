// Stage 0 I/O (docs/method.md "Pipeline"): the dispatcher from files and MeshFormat to the
// per-format readers and writers (obj.cpp, off.cpp, ply.cpp, stl.cpp, draco.cpp, json_stream.cpp).
// See mesh_io.h for why OBJ/OFF/PLY/STL do not go through OpenMesh.
#include "io/mesh_io.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "io/formats.h"
#include "io/json_stream.h"

namespace dupin {

namespace io {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError("io: cannot open '" + path + "' for reading: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IOError("io: error reading '" + path + "'");
  return std::move(ss).str();
}

void write_file(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IOError("io: cannot open '" + path + "' for writing: " + std::strerror(errno));
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw IOError("io: error writing '" + path + "'");
}

namespace {

RawMesh read_by_format(const std::string& bytes, MeshFormat format, FaceAttributes* attr,
                       long long max_faces) {
  switch (format) {
    case MeshFormat::Obj: return read_obj(bytes);
    case MeshFormat::Off: return read_off(bytes);
    case MeshFormat::Ply: return read_ply(bytes, attr);
    case MeshFormat::Stl: return read_stl(bytes);
    case MeshFormat::Draco: return read_draco(bytes, max_faces);
    case MeshFormat::Json: return read_json_mesh(bytes, max_faces);  // streamed, no DOM
    default: throw IOError("io: cannot tell the mesh format from the content (expected OBJ, OFF, PLY, STL, Draco or JSON)");
  }
}

}  // namespace

}  // namespace io

using namespace io;

RawMesh read_mesh(const std::string& path) {
  std::string bytes = read_file(path);
  MeshFormat f = format_from_extension(path);
  return read_mesh_from_memory(bytes, f);
}

RawMesh read_mesh_from_memory(const std::string& bytes, MeshFormat format, FaceAttributes* attr,
                              long long max_faces) {
  // application/octet-stream → Draco and text/plain → OBJ are guesses: let unmistakable
  // content (a PLY/OFF/STL/JSON/Draco signature) override them.
  if (format == MeshFormat::Unknown) {
    format = sniff_format(bytes);
  } else if ((format == MeshFormat::Draco && bytes.compare(0, 5, "DRACO") != 0) ||
             format == MeshFormat::Obj) {
    MeshFormat sniffed = sniff_format(bytes);
    if (sniffed != MeshFormat::Unknown && sniffed != MeshFormat::Obj) format = sniffed;
  }
  if (attr) *attr = {};
  try {
    return read_by_format(bytes, format, attr, max_faces);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw IOError(std::string("io: ") + to_string(format) + ": out of memory while reading (the input declares more data than it holds?)");
  } catch (const std::length_error&) {
    throw IOError(std::string("io: ") + to_string(format) + ": the input declares an impossible size");
  }
}

void write_mesh(const std::string& path, const PolyMesh& m, const FaceAttributes& attr, const WriteOptions& wo) {
  MeshFormat f = format_from_extension(path);
  if (f == MeshFormat::Unknown)
    throw IOError("io: cannot tell the output format from '" + path + "' (use .obj, .off, .ply, .stl, .drc or .json)");
  write_file(path, write_mesh_to_memory(m, f, attr, wo));
}

std::string write_mesh_to_memory(const PolyMesh& m, MeshFormat format, const FaceAttributes& attr,
                                 const WriteOptions& wo) {
  switch (format) {
    case MeshFormat::Obj: return write_obj(m);
    case MeshFormat::Off: return write_off(m);
    case MeshFormat::Ply: return write_ply(m, attr, wo.binary);
    case MeshFormat::Stl: return write_stl(m, wo.binary);
    case MeshFormat::Draco: return write_draco(m, wo.draco_quantization_bits);
    case MeshFormat::Json: return mesh_to_json(m).dump();
    default: throw IOError("io: no writer for an unknown format");
  }
}

}  // namespace dupin
