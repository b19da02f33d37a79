// Text helpers of motion/format.h: printf into a string, escaping of echoed user text, and the
// shared prefix that file names of one data set carry.
#include <gtest/gtest.h>

#include "motion/format.h"

namespace tv {
namespace {

TEST(Format, PrintfIntoAString) {
    EXPECT_EQ(format("%d frames at %.1f fps", 63, 12.5), "63 frames at 12.5 fps");
}

TEST(Format, PrintableEscapesControlCharacters) {
    EXPECT_EQ(printable("a person\twalks\n"), "a person\\x09walks\\x0a");
    EXPECT_EQ(printable("plain text"), "plain text");
}

TEST(Format, DropSharedPrefixUpToASeparator) {
    std::vector<std::string> names = {"dataset-1_walk_normal_001", "dataset-1_walk_old_001", "dataset-1_run_normal_001"};
    drop_shared_prefix(names);
    EXPECT_EQ(names, (std::vector<std::string>{"walk_normal_001", "walk_old_001", "run_normal_001"}));
    names = {"set_walk_a", "set_walk_b"};
    drop_shared_prefix(names);
    EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
    names = {"walk", "walking"};  // no separator in the shared part: left alone
    drop_shared_prefix(names);
    EXPECT_EQ(names, (std::vector<std::string>{"walk", "walking"}));
    names = {"clip_", "clip_b"};  // a name that would become empty stays whole
    drop_shared_prefix(names);
    EXPECT_EQ(names, (std::vector<std::string>{"clip_", "b"}));
    names = {"only_one"};
    drop_shared_prefix(names);
    EXPECT_EQ(names.front(), "only_one");
}

}  // namespace
}  // namespace tv
