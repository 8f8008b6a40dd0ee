// Variables that plugins declare for themselves (FactorSetup::DeclareVariable):
// what the engine makes of a request, and the plugin errors for bad ones.
#include <gtest/gtest.h>

#include "kestrel/error.hpp"
#include "pipeline/variables.hpp"

namespace kestrel {
namespace {

TEST(VariableRequest, IsNamedAfterTheInstanceWithDefaults) {
  VariableRequest r;
  r.name = "reference_height";
  VariableDecl d = VariableFromRequest(r, "baro");
  EXPECT_EQ(d.info.name, "baro.reference_height");
  EXPECT_EQ(d.info.kind, VariableKind::kVector);
  EXPECT_EQ(d.info.dim, 1);
  EXPECT_EQ(d.initial, std::vector<double>{0.0});
  EXPECT_FALSE(d.prior);
  r.kind = VariableKind::kRotation;
  r.prior_sigma = {0.1, 0.1, 0.2};
  d = VariableFromRequest(r, "imu");
  EXPECT_EQ(d.info.dim, 3);
  EXPECT_EQ(d.initial, (std::vector<double>{0, 0, 0, 1}));
  ASSERT_TRUE(d.prior);
  EXPECT_EQ(d.prior->mean, d.initial);
  EXPECT_EQ(d.prior->sigma, r.prior_sigma);
}

TEST(VariableRequest, BadRequestsArePluginErrorsNamingTheInstance) {
  auto error = [](VariableRequest r) {
    try {
      VariableFromRequest(r, "baro");
    } catch (const PluginError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  VariableRequest ok;
  ok.name = "offset";
  VariableRequest r = ok;
  r.name = "Offset!";
  EXPECT_NE(error(r).find("factor 'baro': DeclareVariable('Offset!'): a name is 1 to 64 characters"), std::string::npos);
  r = ok;
  r.dim = 4;
  EXPECT_NE(error(r).find("a vector's dim is 1..3, not 4"), std::string::npos);
  r = ok;
  r.initial = {1, 2};
  EXPECT_NE(error(r).find("2 initial values; expected 1"), std::string::npos);
  r = ok;
  r.kind = VariableKind::kRotation;
  r.initial = {0, 0, 0, 2};
  EXPECT_NE(error(r).find("the initial quaternion is not unit (norm 2"), std::string::npos);
  r = ok;
  r.prior_sigma = {-1};
  EXPECT_NE(error(r).find("a prior sigma is not a finite number > 0"), std::string::npos);
  r = ok;
  r.prior_sigma = {1, 1};
  EXPECT_NE(error(r).find("2 prior sigmas; expected 1"), std::string::npos);
  EXPECT_EQ(error(ok), "no error");
}

}  // namespace
}  // namespace kestrel
