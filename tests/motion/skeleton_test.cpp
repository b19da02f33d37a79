// Tests of the MMM skeleton tables against the TEMOS reference (section 1).
#include <set>

#include "motion/skeleton.h"
#include "tests/test_support.h"

namespace tv {

TEST(Skeleton, ParentsMatchReference) {
    const int expected[kNumJoints] = {-1, 0, 1, 2, 3, 3, 5, 6, 3, 8, 9, 0, 11, 12, 13, 14, 0, 16, 17, 18, 19};
    for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(joint_parent(j), expected[j]) << joint_code(j);
}

TEST(Skeleton, ChainsFollowParents) {
    for (int c = 0; c < kNumChains; ++c) {
        const auto& chain = chain_joints(static_cast<Chain>(c));
        for (size_t i = 1; i < chain.size(); ++i) EXPECT_EQ(joint_parent(chain[i]), chain[i - 1]);
    }
}

TEST(Skeleton, MirrorIsAnInvolutionThatSwapsSides) {
    for (int j = 0; j < kNumJoints; ++j) {
        EXPECT_EQ(joint_mirror(joint_mirror(j)), j);
        if (joint_side(j) == Side::Center) EXPECT_EQ(joint_mirror(j), j);
        if (joint_side(j) == Side::Left) EXPECT_EQ(joint_side(joint_mirror(j)), Side::Right);
    }
}

TEST(Skeleton, CodesAndNamesAreUnique) {
    std::set<std::string> codes, names;
    for (int j = 0; j < kNumJoints; ++j) {
        codes.insert(joint_code(j));
        names.insert(joint_display_name(j));
        EXPECT_EQ(joint_from_code(joint_code(j)), j);
    }
    EXPECT_EQ(codes.size(), 21u);
    EXPECT_EQ(names.size(), 21u);
    EXPECT_EQ(joint_from_code("nope"), -1);
}

}  // namespace tv
