// Parameters: the pipeline file, overrides, specs, ranges and messages.
#include <gtest/gtest.h>

#include "cli.h"
#include "error.h"
#include "params.h"
#include "process_params.h"

using namespace isolayer;

namespace {
const std::vector<ParamSpec> specs = {
    number_param("thickness_mm", 0.5, 0.0, 10.0, "mm", "a thickness", true),
    choice_param("method", "heat", {"heat", "exact"}, "a method"),
    list_param("rotate_deg", {0, 0, 0}, 3, "deg", "a rotation"),
    optional_number_param("cut_z", -100, 100, "mm", "a cut"),
    integer_param("iterations", 3, 1, 10, "a count"),
    bool_param("enabled", true, "a switch"),
};

std::string error_of(const std::vector<std::string>& sets) {
  try {
    const PipelineConfig c = load_pipeline({}, sets);
    (void)resolve_params(c, "demo", specs);
    (void)resolve_process_params(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, DefaultsOverridesAndTypes) {
  const PipelineConfig c = load_pipeline({}, {"demo.thickness_mm=2", "demo.method=exact", "demo.rotate_deg=[90, 0, 45]",
                                              "demo.cut_z=-3.5", "demo.enabled=false"});
  const Params p = resolve_params(c, "demo", specs);
  EXPECT_DOUBLE_EQ(p.number("thickness_mm"), 2.0);  // an integer literal is a number too
  EXPECT_EQ(p.choice("method"), "exact");
  EXPECT_EQ(p.list("rotate_deg"), (std::vector<double>{90, 0, 45}));
  EXPECT_EQ(p.optional_number("cut_z"), -3.5);
  EXPECT_EQ(p.integer("iterations"), 3);
  EXPECT_FALSE(p.boolean("enabled"));
  const Params d = resolve_params(load_pipeline({}, {}), "demo", specs);
  EXPECT_FALSE(d.optional_number("cut_z").has_value());
  EXPECT_NE(p.canonical(), d.canonical());
}

TEST(Params, TheDefaultPipelineHoldsThePapersValues) {
  const PipelineConfig c = load_pipeline({}, {});
  const Params p = resolve_process_params(c);
  EXPECT_EQ(p.number("nozzle_mm"), 1.0);
  EXPECT_EQ(p.number("step_over_mm"), 1.0);
  EXPECT_EQ(p.number("tau0_mm"), 0.5);
  EXPECT_EQ(p.number("tau_max_mm"), p.number("step_over_mm"));
  EXPECT_EQ(p.number("ht_threshold"), 1.5);
  ASSERT_FALSE(c.stages.empty());
  EXPECT_EQ(c.stages.front().name, "field");
  EXPECT_EQ(c.stages.front().inputs, std::vector<std::string>{"mesh"});
}

TEST(Params, BadValuesNameTheKeyAndTheRange) {
  EXPECT_NE(error_of({"demo.thickness_mm=-1"}).find("demo.thickness_mm: -1 is out of range (allowed: (0, 10] mm)"),
            std::string::npos)
      << error_of({"demo.thickness_mm=-1"});
  EXPECT_NE(error_of({"demo.thickness_mm=0"}).find("out of range"), std::string::npos);
  EXPECT_NE(error_of({"demo.method=magic"}).find("one of heat, exact"), std::string::npos);
  EXPECT_NE(error_of({"demo.rotate_deg=[1,2]"}).find("2 entries"), std::string::npos);
  EXPECT_NE(error_of({"demo.iterations=2.5"}).find("not an integer"), std::string::npos);
  EXPECT_NE(error_of({"demo.nonsense=1"}).find("unknown parameter 'demo.nonsense'"), std::string::npos);
  EXPECT_NE(error_of({"demo.cut_z=nan"}).find("out of range"), std::string::npos);
  EXPECT_NE(error_of({"process.step_over_mm=0"}).find("process.step_over_mm"), std::string::npos);
  EXPECT_NE(error_of({"process.tau_min_mm=0.8", "process.tau_max_mm=0.6"}).find("must not exceed"), std::string::npos);
  EXPECT_NE(error_of({"nodot=1"}).find("expected section.key=value"), std::string::npos);
}

TEST(Params, PipelineFileErrorsNameTheFile) {
  const auto dir = test::temp_dir("toml");
  test::write_text(dir / "broken.toml", "[pipeline]\nstages = [ { name = \"field\" \n");
  try {
    (void)load_pipeline(dir / "broken.toml", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.toml"), std::string::npos) << e.what();
  }
  test::write_text(dir / "cycle.toml", "[pipeline]\nstages = [ { name = \"a\", inputs = [\"b\"] } ]\n");
  EXPECT_THROW((void)load_pipeline(dir / "cycle.toml", {}), InputError);
  EXPECT_THROW((void)load_pipeline(dir / "missing.toml", {}), InputError);
}
