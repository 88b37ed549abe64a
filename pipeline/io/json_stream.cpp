// Bounded JSON reading (json_stream.h): one SAX handler that builds a DOM for everything but the
// mesh arrays, refuses deep nesting as it opens, and streams "vertices"/"faces" into a RawMesh.
#include "io/json_stream.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/errors.h"

namespace dupin {

void StreamedMesh::throw_if_bad() const {
  if (!vertices_error.empty()) throw InvalidInput(vertices_error, vertices_field);
  if (!faces_error.empty()) throw InvalidInput(faces_error, faces_field);
}

namespace {

using json = nlohmann::json;

enum class Stop { None, Depth, Values, Syntax, Range };

// A member streamed into a StreamedMesh: "vertices" or "faces" of a mesh object, or a non-array
// value in their place that is skipped.
struct Capture {
  StreamedMesh* slot = nullptr;
  bool faces = false;
  bool skip = false;     //!< ignore everything until the member ends (not an array, or bad element)
  int base = 0;          //!< depth inside the member's array
  int count = 0;         //!< numbers in the current vertex
  double xyz[3] = {0, 0, 0};
  std::vector<int> face;
};

class BoundedSax {
 public:
  BoundedSax(int max_depth, long long max_values, long long max_faces, StreamedJson* streamed,
             std::function<void(size_t)> on_memory = {})
      : max_depth_(max_depth), max_values_(max_values), max_faces_(max_faces), out_(streamed),
        on_memory_(std::move(on_memory)) {}

  json root;
  Stop stop = Stop::None;
  size_t error_pos = 0;
  std::string error_what;

  bool null() { return scalar(nullptr); }
  bool boolean(bool v) { return scalar(v); }
  bool number_integer(json::number_integer_t v) {
    if (cap_.slot) return element_integer(v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max(), double(v));
    return scalar(v);
  }
  bool number_unsigned(json::number_unsigned_t v) {
    if (cap_.slot) return element_integer(v > json::number_unsigned_t(std::numeric_limits<int>::max()), double(v));
    return scalar(v);
  }
  bool number_float(json::number_float_t v, const json::string_t&) {
    if (cap_.slot) return element_number(v);
    return scalar(v);
  }
  bool string(json::string_t& v) {
    if (cap_.slot) return element_other();
    return scalar(std::move(v));
  }
  bool binary(json::binary_t&) { return false; }  // never produced by JSON text

  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    if (cap_.slot) return true;
    pending_ = nullptr;
    if (out_ && !stack_.empty() && stack_.back()->is_object()) {
      if (depth_ == 1 && (k == "vertices" || k == "faces")) pending_ = &out_->top;
      if (depth_ == 2 && mesh_object_ == stack_.back() && (k == "vertices" || k == "faces")) pending_ = &out_->nested;
      pending_faces_ = k == "faces";
      if (depth_ == 1) top_key_ = k;
    }
    key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t pos, const std::string&, const nlohmann::detail::exception& ex) {
    stop = ex.id >= 400 && ex.id < 500 ? Stop::Range : Stop::Syntax;
    error_pos = pos;
    error_what = ex.what();
    return false;
  }

 private:
  // -- DOM ---------------------------------------------------------------------------------------
  json* add(json&& v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    json& slot = top[key_];
    slot = std::move(v);
    return &slot;
  }

  bool count_value() {
    if (max_values_ >= 0 && ++values_ > max_values_) {
      stop = Stop::Values;
      return false;
    }
    return true;
  }

  template <class T>
  bool scalar(T&& v) {
    if (cap_.slot) return element_other();
    if (pending_) {  // "vertices": 3 — present, not an array
      begin_member(false);
      cap_ = Capture{};
      return true;
    }
    if (!count_value()) return false;
    add(json(std::forward<T>(v)));
    return true;
  }

  bool open(bool array) {
    if (++depth_ > max_depth_) {
      stop = Stop::Depth;
      return false;
    }
    if (cap_.slot) {
      const int rel = depth_ - cap_.base;
      if (rel == 1 && !cap_.skip) {  // an element of the member's array
        if (!array) return element_error(), true;
        cap_.count = 0;
        cap_.face.clear();
      } else if (rel == 2 && !cap_.skip) {
        element_error(cap_.faces ? " must be an integer" : "");
      }
      return true;
    }
    if (pending_) {
      begin_member(array);
      cap_.base = depth_;
      cap_.skip = !array;
      return true;
    }
    if (!count_value()) return false;
    json* c = add(array ? json::array() : json::object());
    if (!array && depth_ == 2 && top_key_ == "mesh" && stack_.size() == 1) {
      mesh_object_ = c;
      if (out_) out_->nested = StreamedMesh{};
    }
    stack_.push_back(c);
    return true;
  }

  bool close() {
    --depth_;
    if (cap_.slot) {
      if (depth_ < cap_.base) {
        cap_ = Capture{};  // the member's array (or skipped value) ended
      } else if (depth_ == cap_.base && !cap_.skip) {
        return finish_element();
      }
      return true;
    }
    stack_.pop_back();
    return true;
  }

  // -- streamed mesh members -----------------------------------------------------------------
  void begin_member(bool array) {
    StreamedMesh& s = *pending_;
    cap_ = Capture{};
    cap_.slot = &s;
    cap_.faces = pending_faces_;
    if (cap_.faces) {
      s.has_faces = true;
      s.faces_array = array;
      s.mesh.F.clear();
      s.faces_error.clear();
    } else {
      s.has_vertices = true;
      s.vertices_array = array;
      s.mesh.V.clear();
      s.vertices_error.clear();
    }
    pending_ = nullptr;
  }

  std::string element_name() const {
    const size_t i = cap_.faces ? cap_.slot->mesh.F.size() : cap_.slot->mesh.V.size();
    return (cap_.faces ? "faces[" : "vertices[") + std::to_string(i) + "]";
  }

  // The first bad element is recorded; the rest of the member is skipped.
  void element_error(const std::string& what = {}) {
    StreamedMesh& s = *cap_.slot;
    std::string field = element_name();
    if (cap_.faces) {
      if (!what.empty()) field += "[" + std::to_string(cap_.face.size()) + "]";
      s.faces_field = field;
      s.faces_error = "io: " + field + (what.empty() ? " must be an array of vertex indices" : what);
    } else {
      s.vertices_field = field;
      s.vertices_error = "io: " + field + " must be an array of 3 numbers";
    }
    cap_.skip = true;
  }

  bool element_other() {
    const int rel = depth_ - cap_.base;
    if (!cap_.skip && rel <= 1) element_error(rel == 1 ? " must be an integer" : "");
    return true;
  }

  bool element_number(double v) {
    const int rel = depth_ - cap_.base;
    if (cap_.skip || rel > 1) return true;
    if (rel == 0) return element_error(), true;
    if (cap_.faces) {
      element_error(" must be an integer");
    } else if (cap_.count < 3) {
      cap_.xyz[cap_.count++] = v;
    } else {
      element_error();
    }
    return true;
  }

  bool element_integer(bool out_of_int, double v) {
    const int rel = depth_ - cap_.base;
    if (!cap_.faces || cap_.skip || rel != 1) return element_number(v);
    if (out_of_int) return element_error(" does not fit in a 32-bit index"), true;
    cap_.face.push_back(static_cast<int>(v));
    return true;
  }

  // What both streamed meshes hold: the arrays' capacity and each face's own heap block (glibc:
  // 8 bytes of header, 16-byte granules, 32 at least).
  size_t mesh_bytes() const {
    size_t b = face_heap_;
    for (const StreamedMesh* s : {&out_->top, &out_->nested})
      b += s->mesh.V.capacity() * sizeof(Vec3) + s->mesh.F.capacity() * sizeof(std::vector<int>);
    return b;
  }

  bool finish_element() {
    RawMesh& m = cap_.slot->mesh;
    if (on_memory_ && (++elements_ & 0xffff) == 0) on_memory_(mesh_bytes());
    if (cap_.faces) {
      if (static_cast<long long>(m.F.size()) >= max_faces_)
        throw TooLarge("request: the mesh has more than " + std::to_string(max_faces_) + " faces (the limit)", "faces");
      m.F.push_back(cap_.face);
      face_heap_ += std::max<size_t>(32, (4 * cap_.face.size() + 8 + 15) / 16 * 16);
    } else {
      if (cap_.count != 3) return element_error(), true;
      if (static_cast<long long>(m.V.size()) >= 3 * max_faces_ + 3)
        throw TooLarge("request: the mesh has more than " + std::to_string(3 * max_faces_ + 3) +
                           " vertices (3 x the face limit + 3)", "vertices");
      m.V.emplace_back(cap_.xyz[0], cap_.xyz[1], cap_.xyz[2]);
    }
    return true;
  }

  const int max_depth_;
  const long long max_values_, max_faces_;
  StreamedJson* out_;
  std::function<void(size_t)> on_memory_;
  size_t elements_ = 0, face_heap_ = 0;
  int depth_ = 0;
  long long values_ = 0;
  std::vector<json*> stack_;
  std::string key_, top_key_;
  json* mesh_object_ = nullptr;
  StreamedMesh* pending_ = nullptr;
  bool pending_faces_ = false;
  Capture cap_;
};

// Throws InvalidInput / TooLarge for the stop the handler recorded.
[[noreturn]] void throw_stop(const BoundedSax& sax, const std::string& who, const std::string& field, int max_depth,
                             long long max_values) {
  switch (sax.stop) {
    case Stop::Depth:
      throw InvalidInput(who + ": JSON nested deeper than " + std::to_string(max_depth) + " levels", field);
    case Stop::Values:
      throw TooLarge(who + ": more than " + std::to_string(max_values) + " JSON values outside the mesh arrays", field);
    case Stop::Range: throw InvalidInput(who + ": malformed JSON (" + sax.error_what + ")", field);
    default:
      throw InvalidInput(who + ": malformed JSON at byte " + std::to_string(sax.error_pos) + " (" + sax.error_what + ")",
                         field);
  }
}

}  // namespace

json parse_json_bounded(std::string_view text, const std::string& who, const std::string& field, int max_depth,
                        long long max_values, bool* malformed) {
  BoundedSax sax(max_depth, max_values, kMaxReadFaces, nullptr);
  if (malformed) *malformed = false;
  if (json::sax_parse(text.begin(), text.end(), &sax)) return std::move(sax.root);
  if (malformed && (sax.stop == Stop::Syntax || sax.stop == Stop::Range)) {
    *malformed = true;
    return nullptr;
  }
  throw_stop(sax, who, field, max_depth, max_values);
}

StreamedJson parse_json_streaming(std::string_view text, const JsonStreamLimits& limits, const std::string& who,
                                  const std::string& field) {
  StreamedJson out;
  BoundedSax sax(limits.max_depth, limits.max_dom_values, limits.max_faces, &out, limits.on_memory);
  if (!json::sax_parse(text.begin(), text.end(), &sax))
    throw_stop(sax, who, field, limits.max_depth, limits.max_dom_values);
  out.doc = std::move(sax.root);
  return out;
}

RawMesh read_json_mesh(std::string_view text, long long max_faces) {
  StreamedJson s;
  try {
    s = parse_json_streaming(text, {.max_faces = max_faces, .on_memory = {}}, "io: json");
  } catch (const InvalidInput& e) {
    throw IOError(e.what());
  }
  if (!s.doc.is_object()) throw InvalidInput("io: a JSON mesh must be an object with \"vertices\" and \"faces\"");
  if (!s.top.vertices_array) throw InvalidInput("io: JSON mesh needs \"vertices\": an array of [x, y, z]", "vertices");
  if (!s.top.faces_array) throw InvalidInput("io: JSON mesh needs \"faces\": an array of vertex index arrays", "faces");
  s.top.throw_if_bad();
  return std::move(s.top.mesh);
}

}  // namespace dupin
