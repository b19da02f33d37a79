// The window's session (app/session/session.h) against the CLI's own generation code
// (generate_motions of app/model_commands.h, what `temos-viz --headless --text ...` runs): the same
// request gives byte-identical joints and the same labels and provenance, for sampled and mean
// generation and for interpolations between a text and a motion file. Also the session's own
// behaviour: the memo serves a repeated alpha without the model, strips hide the other samples, a
// model swap takes the old latents off the map, and refused requests come back as messages.
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "app/model_commands.h"
#include "app/session/session.h"
#include "motion/export_file.h"
#include "tests/app/random_bundle.h"
#include "tests/test_support.h"

namespace tv {
namespace {

std::vector<SessionEvent> run_until_idle(Session& s) {
    EXPECT_TRUE(s.wait_idle(120)) << "the session's worker did not finish";
    return s.poll();
}

void load(Session& s, const std::string& model) {
    s.load_model(model);
    const std::vector<SessionEvent> events = run_until_idle(s);
    ASSERT_EQ(events.size(), 1u);
    ASSERT_EQ(events[0].kind, SessionEvent::Kind::kModelLoaded) << events[0].message;
}

std::vector<Motion> samples_of(const Session& s, SampleOrigin origin) {
    std::vector<Motion> out;
    for (const Sample& m : s.samples().all())
        if (m.origin == origin) out.push_back(m.motion);
    return out;
}

void expect_identical(const std::vector<Motion>& session, const std::vector<Motion>& cli) {
    ASSERT_EQ(session.size(), cli.size());
    for (size_t i = 0; i < cli.size(); ++i) {
        SCOPED_TRACE("motion " + std::to_string(i) + " (" + cli[i].label + ")");
        ASSERT_EQ(session[i].frames(), cli[i].frames());
        EXPECT_EQ(std::memcmp(session[i].joints.data(), cli[i].joints.data(), cli[i].joints.size() * sizeof(cli[i].joints[0])), 0)
            << "joints differ";
        EXPECT_EQ(session[i].fps, cli[i].fps);
        EXPECT_EQ(session[i].label, cli[i].label);
        const MotionProvenance &a = session[i].provenance, &b = cli[i].provenance;
        EXPECT_EQ(a.source, b.source);
        EXPECT_EQ(a.text, b.text);
        EXPECT_EQ(a.seed, b.seed);
        EXPECT_EQ(a.fact, b.fact);
        EXPECT_EQ(a.sample_index, b.sample_index);
        EXPECT_EQ(a.feet_cleaned, b.feet_cleaned);
    }
}

class SessionTest : public ::testing::Test {
protected:
    void SetUp() override {
        model_ = test::shipped_default_model();
        if (model_.empty()) GTEST_SKIP() << "skipped: no default model under assets/";
    }
    std::string model_;
};

TEST_F(SessionTest, GenerationEqualsTheCli) {
    Session s;
    load(s, model_);
    for (const bool mean : {false, true}) {
        SCOPED_TRACE(mean ? "mean" : "sampled");
        CliParams p;
        p.model_dir = model_;
        p.texts = {"a person walks forward"};
        p.samples = 3;
        p.seed = 5;
        p.fact = 0.75;
        p.mean = mean;
        p.duration = {4.0, false};
        const std::vector<Motion> cli = generate_motions(p);

        PromptRequest r;
        r.text = "a person walks forward";
        r.samples = 3;
        r.seed = 5;
        r.fact = 0.75f;
        r.mean = mean;
        r.duration_seconds = 4.0;
        s.generate(r);
        const std::vector<SessionEvent> events = run_until_idle(s);
        ASSERT_EQ(events.size(), 1u);
        EXPECT_EQ(events[0].kind, SessionEvent::Kind::kGenerated) << events[0].message;
        expect_identical(samples_of(s, SampleOrigin::kGenerated), cli);
        EXPECT_EQ(s.history()[0].text, r.text);
        EXPECT_EQ(s.timeline().frames(), 50);
    }
}

TEST_F(SessionTest, InterpolationEqualsTheCli) {
    // End B is a motion file: a generated run written as NPY.
    const std::string dir = test::make_temp_dir("session_interp");
    const std::string file = dir + "/run.npy";
    {
        CliParams p;
        p.model_dir = model_;
        p.texts = {"a person runs forward"};
        export_motions_to_file(file, generate_motions(p), ExportFileOptions{});
    }
    Session s;
    load(s, model_);
    for (const bool spherical : {false, true}) {
        for (const bool use_mean : {false, true}) {
            SCOPED_TRACE(std::string(spherical ? "spherical" : "linear") + (use_mean ? ", means" : ", shared eps"));
            CliParams p;
            p.model_dir = model_;
            p.interpolate = {"a person walks forward", file};
            p.steps = 4;
            p.seed = 3;
            p.fact = 1.25;
            p.spherical = spherical;
            p.interpolate_mean = use_mean;
            const std::vector<Motion> cli = generate_motions(p);

            InterpolateRequest r;
            r.a = LatentEndpoint::from_text("a person walks forward");
            r.b = LatentEndpoint::from_file(file);
            r.alphas = interpolation_alphas(4);
            r.options.spherical = spherical;
            r.options.use_mean = use_mean;
            r.options.seed = 3;
            r.options.fact = 1.25;
            s.interpolate(r);
            const std::vector<SessionEvent> events = run_until_idle(s);
            ASSERT_EQ(events.size(), 1u);
            EXPECT_EQ(events[0].kind, SessionEvent::Kind::kInterpolated) << events[0].message;
            expect_identical(samples_of(s, SampleOrigin::kInterpolation), cli);
            EXPECT_EQ(cli[0].provenance.text, "a person walks forward -> run.npy");

            // One alpha of the strip again: served from the memo, the same motion.
            InterpolateRequest one = r;
            one.alphas = {r.alphas[2]};
            s.interpolate(one);
            const std::vector<SessionEvent> again = s.poll();
            ASSERT_EQ(again.size(), 1u);
            EXPECT_TRUE(again[0].cached);
            expect_identical(samples_of(s, SampleOrigin::kInterpolation), {cli[2]});
        }
    }
}

TEST_F(SessionTest, StripsHideTheOtherSamplesAndModelSwapsClearLatents) {
    Session s;
    load(s, model_);
    PromptRequest r;
    r.text = "a person waves";
    s.generate(r);
    run_until_idle(s);
    ASSERT_EQ(s.samples().size(), 3);
    ASSERT_FALSE(s.samples()[0].latent.empty());
    InterpolateRequest q;
    q.a = LatentEndpoint::from_text("a person walks");
    q.b = LatentEndpoint::from_text("a person bows");
    q.alphas = interpolation_alphas(3);
    s.interpolate(q);
    run_until_idle(s);
    EXPECT_EQ(s.samples().visible_indices().size(), 3u) << "only the strip stays visible";
    EXPECT_EQ(s.interpolation_cache().encodings(), 2);

    const int version = s.samples().version();
    load(s, model_);
    EXPECT_GT(s.samples().version(), version);
    for (const Sample& m : s.samples().all()) EXPECT_TRUE(m.latent.empty()) << "latents of the old model stay off the map";
    EXPECT_EQ(s.interpolation_cache().encodings(), 0);
}

TEST_F(SessionTest, AStaleDecodeDoesNotReplaceAnAlphaServedFromTheMemo) {
    Session s;
    load(s, model_);
    InterpolateRequest q;
    q.a = LatentEndpoint::from_text("a person walks");
    q.b = LatentEndpoint::from_text("a person runs");
    q.alphas = {0.0, 0.5, 1.0};
    s.interpolate(q);
    run_until_idle(s);
    const Motion half = samples_of(s, SampleOrigin::kInterpolation)[1];
    // The slider: 0.3 goes to the worker, then back to 0.5, which the memo answers at once.
    q.alphas = {0.3};
    s.interpolate(q);
    q.alphas = {0.5};
    s.interpolate(q);
    const std::vector<SessionEvent> events = run_until_idle(s);
    ASSERT_EQ(events.size(), 1u) << "the 0.3 result arrives after 0.5 was shown and is dropped";
    EXPECT_TRUE(events[0].cached);
    expect_identical(samples_of(s, SampleOrigin::kInterpolation), {half});
}

TEST_F(SessionTest, SeveralImportsAreSeveralSamples) {
    const std::string dir = test::make_temp_dir("session_imports");
    CliParams p;
    p.model_dir = model_;
    p.texts = {"a person walks forward"};
    p.samples = 3;
    export_motions_to_file(dir + "/walk.bvh", generate_motions(p), ExportFileOptions{});  // walk_0..2.bvh
    Session s;
    load(s, model_);
    for (int i = 0; i < 3; ++i) s.import_motion(dir + "/walk_" + std::to_string(i) + ".bvh");
    const std::vector<SessionEvent> events = run_until_idle(s);
    EXPECT_EQ(events.size(), 3u);
    EXPECT_EQ(s.samples().count(SampleOrigin::kImported), 3) << "a newer import must not supersede an older one";
}

TEST(Session, RefusedRequestsComeBackAsMessages) {
    Session s;
    PromptRequest r;
    r.text = "a person walks";
    s.generate(r);
    s.export_motions("/tmp/never.glb", {});
    const std::vector<SessionEvent> events = s.poll();
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].kind, SessionEvent::Kind::kFailed);
    EXPECT_EQ(events[0].lane, Lane::kGenerate);
    EXPECT_NE(events[0].message.find("no model loaded"), std::string::npos);
    EXPECT_EQ(events[1].lane, Lane::kExport);
    EXPECT_EQ(s.history().size(), 0) << "a refused request is not history";

    s.load_model("/nonexistent/bundle");
    const std::vector<SessionEvent> failed = run_until_idle(s);
    ASSERT_EQ(failed.size(), 1u);
    EXPECT_EQ(failed[0].kind, SessionEvent::Kind::kFailed);
    EXPECT_FALSE(s.model().load_error.empty());
    EXPECT_FALSE(s.model().ready);
}

}  // namespace
}  // namespace tv
