// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "io/validate.h"
#include "core/errors.h"
namespace dupin {
ValidatedMesh validate_mesh(const PolyMesh&, const ValidateOptions&) { throw InvalidInput("validate: not implemented yet"); }
}
