// isolayer-verify post.h5 field.h5 -o verify.h5: the plan judged from print.gcode (beside
// post.h5) and the part's mesh (field.h5) alone, the way the printer will run it. A plan that
// fails the [verify] thresholds is written and reported, and ends with exit status 3 unless
// verify.accept is set.
#include "error.h"
#include "field/field_io.h"
#include "log.h"
#include "post/file_names.h"
#include "post/gstar_code.h"
#include "post/machine_gcode.h"
#include "stage_cli.h"
#include "text_file.h"
#include "verify.h"
#include "verify_io.h"
#include "verify_params.h"

using namespace isolayer;

namespace {


void run(const StageContext& ctx) {
  const machine::Machine m = machine::machine_from(ctx.also.at(machine::kMachineSection));
  const verify::VerifyOptions o = verify::options_from(ctx.params, ctx.process, m);
  const std::filesystem::path gcode = ctx.inputs.at(0).parent_path() / post::kGStarFile;
  const std::string gcode_text = read_text_file(gcode);
  const std::vector<post::Move> moves = post::parse_gstar(gcode_text, gcode.string());
  const field::FieldResult field = field::read_field(ctx.inputs.at(1));
  // What the machine runs: its file's joints, which orient the head (verify.h).
  std::optional<verify::MachineRun> run;
  if (m.table.kinematics != "none") {
    const std::filesystem::path file = ctx.inputs.at(0).parent_path() / post::machine_file_name(m.table.kinematics);
    run.emplace();
    run->table = machine::table_options(m.table);
    run->file = file.string();
    try {
      run->joints = post::machine_joints(read_text_file(file), run->table);
    } catch (const std::runtime_error& e) {
      throw InputError(file.string() + ": " + e.what());
    }
  }
  const verify::VerifyResult r = verify::verify_plan(moves, field.mesh, o, run ? &*run : nullptr);
  const bool accept = ctx.params.boolean("accept");
  verify::write_verify(ctx.output, r, verify::report(r, accept, post::kGStarFile), gcode_text, ctx.provenance());
  if (r.passed()) {
    log_line("the plan passes verification");
    return;
  }
  std::string why;
  for (const auto& f : r.failures) why += "\n  - " + f;
  if (accept) {
    log_line("warning: the plan fails verification and is accepted (verify.accept = true):" + why);
    return;
  }
  throw PlanRejected(gcode.string() + " fails verification (verify.accept=true keeps it anyway):" + why);
}

}  // namespace

int main(int argc, char** argv) {
  const StageProgram program{"verify", "the plan verified from print.gcode and the part's mesh: volume, coverage, beads outside, unsupported beads, head collisions",
                             {"POST.h5", "FIELD.h5"}, verify::param_specs(), run,
                             {{machine::kMachineSection, machine::machine_param_specs()}}};
  return stage_main(argc, argv, program);
}
