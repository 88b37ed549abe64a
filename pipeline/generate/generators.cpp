// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "generate/generators.h"
#include "core/errors.h"
namespace dupin {
TriMesh generate_shape(const std::string&, const GeneratorOptions&) { throw InvalidInput("generate: not implemented yet"); }
std::vector<std::string> generator_names() { return {}; }
}
