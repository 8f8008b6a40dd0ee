// A flag stream against a reference flag stream: counts by a zero-order hold of
// the reference, with equal stamps in either delivery order, flags outside the
// reference's span counted apart, and a late-stamped flag still compared.
#include <gtest/gtest.h>

#include "evaluation/flag_agreement.hpp"
#include "kestrel/error.hpp"

namespace kestrel {
namespace {

Measurement Ref(Time t, double v) {
  Measurement m;
  m.stamp = t;
  m.type = "flag";
  m.values = Eigen::VectorXd::Constant(1, v);
  m.origin = "labels.csv:" + std::to_string(t);
  return m;
}

TEST(FlagAgreement, HoldsTheReferenceAndCountsTheFourCases) {
  FlagAgreement a("/labels");
  a.Flag(5, true);  // before the reference starts
  a.Reference(Ref(10, 1));
  a.Flag(10, true);   // TP (same stamp, reference first)
  a.Flag(15, false);  // FN (held 1)
  a.Flag(20, false);  // same stamp as the next reference sample, which comes after it: TN
  a.Reference(Ref(20, 0));
  a.Flag(25, true);  // FP
  a.Reference(Ref(30, 1));
  a.Flag(30, true);  // TP: the last reference sample's stamp
  a.Flag(40, true);  // after the reference's last sample
  a.Finish();
  const auto& c = a.counts();
  EXPECT_EQ(c.reference, "/labels");
  EXPECT_EQ(c.true_positive, 2);
  EXPECT_EQ(c.false_negative, 1);
  EXPECT_EQ(c.true_negative, 1);
  EXPECT_EQ(c.false_positive, 1);
  EXPECT_EQ(c.before_reference, 1);
  EXPECT_EQ(c.after_reference, 1);
  EXPECT_EQ(c.compared(), 5);
}

TEST(FlagAgreement, ALateStampedFlagUsesTheSampleThatHeldThen) {
  // A stream may emit a flag stamped before reference samples already delivered.
  FlagAgreement a("/labels");
  a.Reference(Ref(10, 1));
  a.Reference(Ref(20, 0));
  a.Reference(Ref(30, 0));
  a.Flag(15, true);  // held 1 at 15: TP
  a.Flag(25, true);  // held 0: FP
  a.Finish();
  EXPECT_EQ(a.counts().true_positive, 1);
  EXPECT_EQ(a.counts().false_positive, 1);
  EXPECT_EQ(a.counts().before_reference, 0);
}

TEST(FlagAgreement, MatchesABruteForceCountOnARandomSequence) {
  std::vector<std::pair<Time, bool>> ref, flags;
  unsigned state = 7;
  auto bit = [&] { return ((state = state * 1103515245u + 12345u) >> 16) & 1u; };
  for (Time t = 100; t < 5000; t += 7) ref.push_back({t, bit() != 0});
  for (Time t = 50; t < 5100; t += 3) flags.push_back({t, bit() != 0});
  FlagAgreement a("/r");
  std::size_t i = 0, j = 0;
  while (i < ref.size() || j < flags.size()) {  // time order; at equal stamps the flag first
    if (j < flags.size() && (i == ref.size() || flags[j].first <= ref[i].first)) {
      a.Flag(flags[j].first, flags[j].second);
      ++j;
    } else {
      a.Reference(Ref(ref[i].first, ref[i].second ? 1 : 0));
      ++i;
    }
  }
  a.Finish();
  long tp = 0, fp = 0, fn = 0, tn = 0, before = 0, after = 0;
  for (const auto& [t, f] : flags) {
    if (t < ref.front().first) { ++before; continue; }
    if (t > ref.back().first) { ++after; continue; }
    std::size_t k = 0;
    while (k + 1 < ref.size() && ref[k + 1].first <= t) ++k;
    const bool r = ref[k].second;
    tp += f && r;
    fp += f && !r;
    fn += !f && r;
    tn += !f && !r;
  }
  const auto& c = a.counts();
  EXPECT_EQ(c.true_positive, tp);
  EXPECT_EQ(c.false_positive, fp);
  EXPECT_EQ(c.false_negative, fn);
  EXPECT_EQ(c.true_negative, tn);
  EXPECT_EQ(c.before_reference, before);
  EXPECT_EQ(c.after_reference, after);
  EXPECT_GT(c.compared(), 1000);
}

TEST(FlagAgreement, AReferenceValueOtherThanZeroOrOneNamesItsOrigin) {
  FlagAgreement a("/labels");
  try {
    a.Reference(Ref(3, 0.5));
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("labels.csv:3: reference flag of topic '/labels' must be 0 or 1, found 0.5"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace kestrel
