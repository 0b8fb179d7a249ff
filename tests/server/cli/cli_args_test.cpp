#include "server/cli/cli_args.hpp"

#include <gtest/gtest.h>

namespace drift::cli {
namespace {

TEST(CliArgs, ValuesFlagsAndPositionals) {
  const CliArgs a({"--map", "m.yaml", "--cells", "--lambda=2.5", "extra"}, {"map", "lambda"}, {"cells"});
  EXPECT_EQ(a.get("map"), "m.yaml");
  EXPECT_TRUE(a.has("cells"));
  EXPECT_DOUBLE_EQ(a.number("lambda", 0), 2.5);
  EXPECT_DOUBLE_EQ(a.number("missing", 7), 7);
  ASSERT_EQ(a.positional().size(), 1u);
}

TEST(CliArgs, UnknownDuplicateOrMissingValuesAreUsageErrors) {
  EXPECT_THROW(CliArgs({"--nope", "1"}, {"map"}, {}), UsageError);
  EXPECT_THROW(CliArgs({"--map", "a", "--map", "b"}, {"map"}, {}), UsageError);
  EXPECT_THROW(CliArgs({"--map"}, {"map"}, {}), UsageError);
  EXPECT_THROW(CliArgs({"--cells=1"}, {}, {"cells"}), UsageError);
}

TEST(CliArgs, NumbersAndPairsAreStrict) {
  const CliArgs a({"--x", "1.5abc", "--p", "1,nan", "--q", "3", "--r", "2.5,-1"}, {"x", "p", "q", "r"}, {});
  EXPECT_THROW(a.number("x", 0), UsageError);
  EXPECT_THROW(a.pair("p"), UsageError);
  EXPECT_THROW(a.pair("q"), UsageError);
  EXPECT_THROW(a.pair("absent"), UsageError);
  EXPECT_EQ(a.pair("r"), (Point2{2.5, -1.0}));
}

}  // namespace
}  // namespace drift::cli
