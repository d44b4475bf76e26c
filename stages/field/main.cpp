// isolayer-field MESH -o field.h5: validates the solid, prepares it and computes δ* (Eq. 2).
#include "error.h"
#include "field.h"
#include "field_io.h"
#include "field_params.h"
#include "log.h"
#include "mesh_io.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

void run(const StageContext& ctx) {
  const field::FieldOptions options = field::options_from(ctx.params, ctx.process);
  const std::string input = ctx.inputs.at(0).string();
  const LoadedMesh loaded = read_solid(ctx.inputs.at(0));
  field::FieldResult result = field::compute_field(loaded.mesh, options, input);
  for (const auto& n : result.notes) log_line(n);  // read_solid has logged its own repairs
  result.notes.insert(result.notes.begin(), loaded.report.notes.begin(), loaded.report.notes.end());
  log_line(std::to_string(result.mesh.F.rows()) + " faces, base " + std::to_string(result.base.face_count) +
           " faces in " + std::to_string(result.base.l0.count()) + " loops, δ*max " + std::to_string(result.delta_max) +
           " mm (" + field::field_method_name(result.method) + ")");
  field::write_field(ctx.output, result, ctx.inputs.at(0).filename().string(), ctx.provenance());
}

}  // namespace

int main(int argc, char** argv) {
  return stage_main(argc, argv,
                    {"field", "Validate a solid, find its base S0 and l0, compute the geodesic field δ* (Eq. 2)",
                     {"MESH"}, field::param_specs(), run});
}
