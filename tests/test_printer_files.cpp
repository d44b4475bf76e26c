// The post stage's files (stages/post/printer_files.h, post_io.h): post.h5 and its side files
// print.gcode and print.<kinematics>.gcode, and the runner's check that a side file changed or
// missing makes the artefact stale.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli.h"
#include "h5file.h"
#include "post_fixtures.h"
#include "post_io.h"
#include "printer_files.h"
#include "provenance.h"
#include "runner.h"

using namespace isolayer;
using namespace isolayer::post;
using namespace isolayer::test;

TEST(PostFiles, SideFilesThatChangeMakeTheArtefactStale) {
  path::Toolpath tp;
  path::Pass p = disk_pass(3, 0.5, 3 * kDeg);
  tp.passes = {p};
  PostOptions o;
  o.kinematics = "bc";
  o.machine = MachineCodeOptions{};
  const PrinterFiles files = make_printer_files(tp, {rectangle(-4, 4, -4, 4, 0.5)}, o, {"test"});
  ASSERT_TRUE(files.replay);
  const auto dir = test::temp_dir("post_side_files");
  h5::Provenance prov;
  prov.stage = "post";
  prov.params_hash = "p";
  prov.build = "b";
  prov.inputs_hash = inputs_hash({});
  write_post(dir / "post.h5", files, "bc", 1.75, {}, prov);
  EXPECT_EQ(test::read_text(dir / "print.gcode"), files.gstar);
  EXPECT_EQ(test::read_text(dir / "print.bc.gcode"), files.machine->text);
  h5::Reader r(dir / "post.h5");
  r.validate("post");
  const auto report = nlohmann::json::parse(*r.string_attribute("", "report"));
  EXPECT_EQ(report["gcode"]["lines"].get<std::size_t>(), files.gstar_lines);
  EXPECT_GT(report["gcode"]["extruded_volume_mm3"].get<double>(), 0);
  EXPECT_GT(report["gcode"]["estimated_time_s"].get<double>(), 0);

  const auto stale = [&] { return run::stale_reason(dir / "post.h5", "post", "p", "b", {}); };
  EXPECT_EQ(stale(), std::nullopt);
  test::write_text(dir / "print.bc.gcode", files.machine->text + "; edited\n");
  EXPECT_EQ(stale(), std::optional<std::string>("side file print.bc.gcode changed"));
  test::write_text(dir / "print.bc.gcode", files.machine->text);
  EXPECT_EQ(stale(), std::nullopt);
  std::filesystem::remove(dir / "print.gcode");
  EXPECT_EQ(stale(), std::optional<std::string>("side file print.gcode is missing"));
}
