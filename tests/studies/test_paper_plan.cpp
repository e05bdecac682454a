// The paper study's plan (studies/paper_plan.h): the full scale is the paper's (its values from
// scenes/paper/paper_values.json), and every figure finds its case.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/errors.h"
#include "studies/paper_plan.h"

namespace sp = granwave::studies::paper;

// The paper: L = 40 l with N = 10000 grains; about 20 realisations for Figs. 3-4, 20 for Fig. 5a,
// 50 for Fig. 5b (its § Preparation and § Pressure and friction effects).
TEST(PaperPlan, FullScaleIsThePapers) {
  const sp::Scale s = sp::scale_of("full");
  EXPECT_EQ(s.n_cell, 10000);
  EXPECT_EQ(s.transient, 20);
  EXPECT_EQ(s.rough, 20);
  EXPECT_EQ(s.smooth, 50);
  EXPECT_THROW(sp::scale_of("huge"), granwave::InputError);
}

// Five pressures, each with the transient (Figs. 3, 4 and c(p)), the rough and the frictionless
// static ensembles (Figs. 5a, 5b), and the size study's third box at 2·10³ N/m: 16 cases. A
// pressure needs as many cells as its largest case has realisations (realisation k of every case
// is cell k), and --max-realizations caps both.
TEST(PaperPlan, EveryFigureFindsItsCase) {
  const std::string scenes = GRANWAVE_SOURCE_DIR "/scenes/paper";
  const sp::Plan plan = sp::make_plan(sp::scale_of("quick"), "/nonexistent/paper", scenes, 0);
  ASSERT_EQ(plan.cases.size(), 16u);
  for (int p = 0; p < static_cast<int>(sp::kPressures.size()); ++p) {
    ASSERT_NE(plan.find(p, 1, 0.3, "hybrid"), nullptr) << p;
    ASSERT_NE(plan.find(p, 2, 0.3, "static"), nullptr) << p;
    ASSERT_NE(plan.find(p, 2, 0.0, "static"), nullptr) << p;
    int most = 0;
    for (const sp::Case& c : plan.cases)
      if (c.pressure == p) most = std::max(most, c.realizations);
    EXPECT_EQ(plan.cells[p], most) << p;
  }
  ASSERT_NE(plan.find(sp::kMain, 3, 0.3, "static"), nullptr);
  EXPECT_EQ(plan.find(sp::kMain, 1, 0.3, "hybrid")->realizations, plan.scale.transient);

  const sp::Plan capped = sp::make_plan(sp::scale_of("quick"), "/nonexistent/paper", scenes, 3);
  for (const sp::Case& c : capped.cases) EXPECT_LE(c.realizations, 3) << c.id;
  for (int n : capped.cells) EXPECT_LE(n, 3);
}
