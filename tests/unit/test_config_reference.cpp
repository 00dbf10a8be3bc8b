// docs/config_reference.md is generated from the readers' defaults; this
// fails when the committed page is stale or a key has no unit and meaning.
#include "core/config_reference.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace {

TEST(ConfigReference, EveryKeyReadIsDocumentedAndEveryDocumentedKeyRead) {
  const std::vector<std::string> gaps = sg::config_reference_gaps();
  std::string all;
  for (const std::string& g : gaps) all += g + "\n";
  EXPECT_TRUE(gaps.empty()) << all << "add them to the table in core/config_reference.cpp";
}

TEST(ConfigReference, CommittedPageMatchesTheCode) {
  std::ifstream in(SOFTGRAIN_SOURCE_DIR "/docs/config_reference.md");
  ASSERT_TRUE(in) << "docs/config_reference.md missing";
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), sg::config_reference_markdown())
      << "docs/config_reference.md is stale: build/release/apps/softgrain config-reference > docs/config_reference.md";
}

TEST(ConfigReference, DefaultsAreTheCodesDefaults) {
  const std::string md = sg::config_reference_markdown();
  EXPECT_NE(md.find("| contact.kn | number | 1000000000.0 | > 0 | Pa/m |"), std::string::npos) << md;
  EXPECT_NE(md.find("| grains.count | integer | 300 | >= 1 | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| piston.velocity | number | 0.05 | > 0 | m/s |"), std::string::npos) << md;
}

}  // namespace
