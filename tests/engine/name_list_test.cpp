// engine/name_list.hpp: how choices are listed in help texts and errors.

#include "sensei/engine/name_list.hpp"

#include <gtest/gtest.h>

namespace sensei::engine {
namespace {

TEST(NameList, JoinsWithCommasAndTheLastSeparator) {
  EXPECT_EQ(join_names({}), "");
  EXPECT_EQ(join_names({"a"}, " or "), "a");
  EXPECT_EQ(join_names({"a", "b"}, " or "), "a or b");
  EXPECT_EQ(join_names({"a", "b", "c"}, " or "), "a, b or c");
  EXPECT_EQ(join_names({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace sensei::engine
