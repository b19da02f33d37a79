// The prompt history (app/state/prompt_history.h): most recent first, one entry per sentence, and
// its JSON form in the settings file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/state/prompt_history.h"

namespace tv {
namespace {

TEST(PromptHistory, MostRecentFirstWithoutDuplicates) {
    PromptHistory h(3);
    h.push({"a person walks", 4.0, 3, 0, 1.0f, false});
    h.push({"a person jumps", 4.0, 3, 0, 1.0f, false});
    h.push({"  A Person   WALKS ", 6.0, 5, 2, 1.0f, false});
    ASSERT_EQ(h.size(), 2);
    EXPECT_EQ(h[0].text, "  A Person   WALKS ");
    EXPECT_EQ(h[0].samples, 5);  // the latest settings of the sentence win
    h.push({"x", 1, 1, 0, 1, false});
    h.push({"y", 1, 1, 0, 1, false});
    ASSERT_EQ(h.size(), 3);  // capacity
    EXPECT_EQ(h[0].text, "y");
    EXPECT_EQ(h[1].text, "x");  // the oldest sentence fell off
    h.push({"   ", 1, 1, 0, 1, false});
    EXPECT_EQ(h.size(), 3);
}

TEST(PromptHistory, JsonRoundTripSkipsBadEntries) {
    PromptHistory h;
    h.push({"a person kicks", 3.2, 4, 11, 0.5f, true});
    nlohmann::json j = h.to_json();
    j.push_back(42);
    j.push_back({{"text", 3}});
    PromptHistory back;
    back.from_json(j);
    ASSERT_EQ(back.size(), 1);
    EXPECT_EQ(back[0], h[0]);
}

}  // namespace
}  // namespace tv
